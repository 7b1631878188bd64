# Notebook-style experiment programs: one file each, jupytext percent cells, sharing the
# report and plotting helpers of notebook.h (PLplot for the SVG figures).
add_library(hpn_notebook_support STATIC notebook.cc)
target_link_libraries(hpn_notebook_support PUBLIC hpn::hpn PkgConfig::PLPLOTCXX PRIVATE hpn_compile_options)

# hpn_notebook(name): the program. notebook.h brings the studies' headers every notebook
# includes: the first notebook precompiles them (an executable, so its flags are the
# others': a static library's would differ in -fpie), the rest reuse them.
function(hpn_notebook name)
  add_executable(${name} ${name}.cc)
  target_link_libraries(${name} PRIVATE hpn_notebook_support hpn_compile_options)
  if(name STREQUAL "hello_posterior")
    hpn_precompile_headers(${name} "${CMAKE_CURRENT_SOURCE_DIR}/notebook.h")
  else()
    hpn_reuse_precompiled_headers(${name} hello_posterior)
  endif()
endfunction()

hpn_notebook(hello_posterior)
add_test(NAME notebook_hello_posterior COMMAND hello_posterior --out ${CMAKE_CURRENT_BINARY_DIR}/hello_posterior_report)
set_tests_properties(notebook_hello_posterior PROPERTIES LABELS notebook)

set(HPN_NOTEBOOKS interventions multistep pixel_nuisance pixel_multistep pixel_adaptation pixel_scoring flow_toys louo cross_task matched_state fingerprint reverse_scoring low_shot_adaptation corrupted_adaptation flow_physics hinge_sweep command_interface stack_kernel stack_closed_loop host_boundary habit_densities ladder)
foreach(notebook ${HPN_NOTEBOOKS})
  hpn_notebook(${notebook})
endforeach()
set(HPN_NOTEBOOKS ${HPN_NOTEBOOKS} PARENT_SCOPE)
# The list `make notebooks` runs, one name per line.
string(REPLACE ";" "\n" HPN_NOTEBOOK_LINES "${HPN_NOTEBOOKS}")
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/notebooks.txt "${HPN_NOTEBOOK_LINES}\n")
# The ladder's studies that draw an arm7 world (hpn/studies/outcomes.h, LadderReadouts:
# the rungs not world_free) and habit_densities: `make notebooks` runs them on every
# --world too.
set(HPN_WORLD_NOTEBOOKS interventions multistep louo cross_task matched_state fingerprint reverse_scoring
    low_shot_adaptation corrupted_adaptation command_interface hinge_sweep flow_physics habit_densities)
string(REPLACE ";" "\n" HPN_WORLD_NOTEBOOK_LINES "${HPN_WORLD_NOTEBOOKS}")
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/world_notebooks.txt "${HPN_WORLD_NOTEBOOK_LINES}\n")
