# hpn_models: worlds, dynamics, habit and flow models.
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
hpn_embed_mjcf(stack/stack.xml hpn/models/stack_physics.h EmbeddedStackMjcf stack_mjcf.cc)
hpn_embed_mjcf(arm7/arm7_scene.xml hpn/models/observation_model.h EmbeddedArm7SceneMjcf arm7_scene_mjcf.cc)

add_library(hpn_models
  "${CMAKE_CURRENT_BINARY_DIR}/stack_mjcf.cc"
  "${CMAKE_CURRENT_BINARY_DIR}/arm7_scene_mjcf.cc"
  mujoco_support.cc
  nuisance.cc
  observation_model.cc
  rendered_observations.cc
  scene_renderer.cc
  stack_operator.cc
  stack_physics.cc
  stack_task.cc
  stack_world.cc
  stack_world_json.cc
  arm7_dynamics.cc
  arm7_operator.cc
  arm7_task.cc
  arm7_world.cc
  adaptation.cc
  conv2d.cc
  pixel_baselines.cc
  pixel_model.cc
  pixel_model_io.cc
  pixel_network.cc
  block_predictor.cc
  diagonal_gaussian.cc
  flow_matching.cc
  flow_model.cc
  dynamics_model.cc
  habit_model.cc
  mixture_head.cc
  mixture_objective.cc
  state_density.cc
  mlp.cc
  operator_style.cc
  model_file.cc
  model_io.cc
  model_training.cc
  normalizer.cc
  linear_assignment.cc
  louo.cc
  optimal_transport.cc
  physics_flow.cc
  regression_network.cc
  regression_objective.cc
  toy_distributions.cc
  trainer.cc
  velocity_field.cc
)
add_library(hpn::models ALIAS hpn_models)
target_link_libraries(hpn_models
  PUBLIC hpn
  PRIVATE PkgConfig::LEMON PkgConfig::OSMESA mujoco::mujoco TBB::tbb $<BUILD_INTERFACE:hpn_compile_options>)
hpn_precompile_headers(hpn_models)
