# metrics module: error measures against circles and ground-truth polylines, eval scoring.
target_sources(fitconnect PRIVATE
  segment_grid.cpp
  metrics.cpp
)
