// Flow-matching flags shared by the `hpn flow` subcommands that train. A flag left out
// keeps the default of what is trained (a toy and a physics flow differ: see
// FlowMatchingOptions and PhysicsFlowOptions::DefaultTraining), so the flags are read
// as optional and applied over those defaults.
#ifndef HPN_TOOL_FLOW_FLAGS_H_
#define HPN_TOOL_FLOW_FLAGS_H_

#include <string>

#include "flags.h"
#include "hpn/models/flows/flow_matching.h"

namespace hpn::cli {

struct FlowTrainingFlags {
  std::string method, pairing;
  double sinkhorn_epsilon = 0.0, learning_rate = 0.0, sigma = 0.0;
  int iterations = 0, batch = 0;

  void Add(Flags& flags) {
    flags.Optional("method", &method, "otcfm or icfm (toys: otcfm; data: icfm)")
        .Optional("pairing", &pairing, "OT pairing for otcfm: exact (default) or sinkhorn")
        .Optional("sinkhorn-epsilon", &sinkhorn_epsilon, "Sinkhorn regularisation, a fraction of the mean cost (0.05)",
                  "epsilon")
        .Optional("iterations", &iterations, "Adam iterations (toys: 20000; data: 6000)")
        .Optional("batch", &batch, "minibatch size (256)", "batch_size")
        .Optional("lr", &learning_rate, "Adam learning rate (1e-3)", "learning_rate")
        .Optional("sigma", &sigma, "width of the probability path (toys: 0.1; data: 0.01)");
  }
  // `t` with the flags that were given; UsageError for a bad method, pairing or value.
  models::FlowMatchingOptions Apply(const Flags& flags, models::FlowMatchingOptions t) const {
    flags.Check([&] {
      if (flags.Given("method")) t.method = models::ParseFlowMatchingMethod(method);
      if (flags.Given("pairing")) t.pairing = models::ParseOtPairing(pairing);
      if (flags.Given("sinkhorn-epsilon")) t.sinkhorn.epsilon = sinkhorn_epsilon;
      if (flags.Given("iterations")) t.iterations = iterations;
      if (flags.Given("batch")) t.batch_size = batch;
      if (flags.Given("lr")) t.learning_rate = learning_rate;
      if (flags.Given("sigma")) t.sigma = sigma;
      t.Validate();
    });
    return t;
  }
};

}  // namespace hpn::cli

#endif  // HPN_TOOL_FLOW_FLAGS_H_
