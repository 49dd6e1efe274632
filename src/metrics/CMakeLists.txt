# metrics module: error measures against circles and ground-truth polylines, eval scoring.
target_sources(fitconnect PRIVATE
  segment_index.cpp
  metrics.cpp
)
