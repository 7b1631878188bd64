// Flow-matching options shared by the `hpn flow` subcommands that train. A flag left out
// keeps the default of what is trained (a toy and a physics flow differ: see
// FlowMatchingOptions and PhysicsFlowOptions::DefaultTraining).
#ifndef HPN_SRC_CLI_FLOW_FLAGS_H_
#define HPN_SRC_CLI_FLOW_FLAGS_H_

#include <optional>
#include <string>

#include "hpn/models/flow_matching.h"
#include "options.h"

namespace hpn::cli {

struct FlowTrainingFlags {
  void Add(po::options_description& options) {
    options.add_options()
        ("method", po::value<std::string>(), "otcfm or icfm (toys: otcfm; data: icfm)")
        ("pairing", po::value<std::string>(), "OT pairing for otcfm: exact (default) or sinkhorn")
        ("sinkhorn-epsilon", po::value<double>(), "Sinkhorn regularisation, a fraction of the mean cost (0.05)")
        ("iterations", po::value<int>(), "Adam iterations (toys: 20000; data: 6000)")
        ("batch", po::value<int>(), "minibatch size (256)")
        ("lr", po::value<double>(), "Adam learning rate (1e-3)")
        ("sigma", po::value<double>(), "width of the probability path (toys: 0.1; data: 0.01)")
        ("seed", po::value<uint64_t>(), "seed of the weights and the draws (0)");
  }
  // `defaults` with the flags given in `values`; throws UsageError for a bad method,
  // pairing or value.
  static models::FlowMatchingOptions Apply(const std::string& command, const po::variables_map& values,
                                           models::FlowMatchingOptions t) {
    try {
      if (values.count("method")) t.method = models::ParseFlowMatchingMethod(values["method"].as<std::string>());
      if (values.count("pairing")) t.pairing = models::ParseOtPairing(values["pairing"].as<std::string>());
      if (values.count("sinkhorn-epsilon")) t.sinkhorn.epsilon = values["sinkhorn-epsilon"].as<double>();
      if (values.count("iterations")) t.iterations = values["iterations"].as<int>();
      if (values.count("batch")) t.batch_size = values["batch"].as<int>();
      if (values.count("lr")) t.learning_rate = values["lr"].as<double>();
      if (values.count("sigma")) t.sigma = values["sigma"].as<double>();
      if (values.count("seed")) t.seed = values["seed"].as<uint64_t>();
      t.Validate();
    } catch (const std::exception& e) {
      throw UsageError{command, e.what()};
    }
    return t;
  }
};

}  // namespace hpn::cli

#endif  // HPN_SRC_CLI_FLOW_FLAGS_H_
