# hpn_models: the networks, dynamics, habits, flows, pixel models and the simulated worlds.
# MJCF scenes embedded as text, so the library needs no files at run time: the stack
# world's (models/stack/stack.xml) and arm7's camera scene (models/arm7/arm7_scene.xml).
function(hpn_embed_mjcf source header function output)
  file(READ "${CMAKE_CURRENT_SOURCE_DIR}/${source}" HPN_MJCF_TEXT)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/${source}")
  set(HPN_MJCF_SOURCE "models/${source}")
  set(HPN_MJCF_HEADER "${header}")
  set(HPN_MJCF_FUNCTION "${function}")
  configure_file("${PROJECT_SOURCE_DIR}/cmake/embedded_mjcf.cc.in" "${CMAKE_CURRENT_BINARY_DIR}/${output}" @ONLY)
endfunction()
hpn_embed_mjcf(stack/stack.xml hpn/models/stack/stack_physics.h EmbeddedStackMjcf stack_mjcf.cc)
hpn_embed_mjcf(arm7/arm7_scene.xml hpn/models/pixels/observation_model.h EmbeddedArm7SceneMjcf arm7_scene_mjcf.cc)

add_library(hpn_models
  # networks/: dense networks, their objectives and the Adam trainer
  networks/folded_predictor.cc
  networks/mixture_objective.cc
  networks/mlp.cc
  networks/normalizer.cc
  networks/regression_network.cc
  networks/regression_objective.cc
  networks/trainer.cc
  # dynamics/: f, the state prior, adaptation and leave-one-user-out
  dynamics/adaptation.cc
  dynamics/dynamics_model.cc
  dynamics/louo.cc
  dynamics/state_density_fit.cc
  # habits/: g as Gaussian, mixture and flow densities; the simulated operators' style
  habits/flow_habits.cc
  habits/gaussian_habits.cc
  habits/habit_layout.cc
  habits/habit_model.cc
  habits/mixture_habits.cc
  habits/operator_style.cc
  # flows/: velocity fields, flow matching, optimal transport, sampling and densities
  flows/flow_matching.cc
  flows/flow_model.cc
  flows/flow_sampling.cc
  flows/linear_assignment.cc
  flows/optimal_transport.cc
  flows/physics_flow.cc
  flows/toy_distributions.cc
  flows/velocity_field.cc
  # pixels/: rendering under nuisance c, and the pixel networks
  "${CMAKE_CURRENT_BINARY_DIR}/arm7_scene_mjcf.cc"
  pixels/conv2d.cc
  pixels/nuisance.cc
  pixels/observation_model.cc
  pixels/pixel_baselines.cc
  pixels/pixel_model.cc
  pixels/pixel_model_io.cc
  pixels/pixel_network.cc
  pixels/rendered_observations.cc
  pixels/scene_renderer.cc
  # arm7/ and stack/: the two simulated worlds
  arm7/arm7_dynamics.cc
  arm7/arm7_operator.cc
  arm7/arm7_task.cc
  arm7/arm7_world.cc
  "${CMAKE_CURRENT_BINARY_DIR}/stack_mjcf.cc"
  stack/stack_operator.cc
  stack/stack_physics.cc
  stack/stack_task.cc
  stack/stack_world.cc
  stack/stack_world_json.cc
  # fitting and saving any model, and MuJoCo's shared handles
  model_file.cc
  model_io.cc
  model_training.cc
  mujoco_support.cc
)
add_library(hpn::models ALIAS hpn_models)
target_include_directories(hpn_models PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})  # model_file.h, mujoco_support.h
target_link_libraries(hpn_models
  PUBLIC hpn hpn_ode hpn_densities
  PRIVATE PkgConfig::LEMON PkgConfig::OSMESA mujoco::mujoco TBB::tbb $<BUILD_INTERFACE:hpn_compile_options>)
hpn_precompile_headers(hpn_models)
