# learn/nn: the multilayer perceptron (forward, backprop), Adam, and the network file format.
target_sources(ltldmp_learn PRIVATE
  mlp.cc
  adam.cc
  mlp_io.cc
)
