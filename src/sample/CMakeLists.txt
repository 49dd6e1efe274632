# sample module: shapes with a known truth, lfs, sampling and noise, truth files, SVG reader.
target_sources(fitconnect PRIVATE
  sample.cpp
  svg.cpp
  truth.cpp
)
