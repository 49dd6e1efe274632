# metrics module sources are added here
target_sources(fitconnect PRIVATE)
