# The algorithm stages (namespace fitconnect::detail). core depends on nothing else of ours.
target_sources(fitconnect PRIVATE
  types.cpp
  neighbors.cpp
  circle_fit.cpp
  curves.cpp
  hnn_crust.cpp
  reconstruct.cpp
)
