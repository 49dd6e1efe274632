# cairo renderer (issue: pictures)
