# Notebook-style experiment programs: one file each, jupytext percent cells.
function(hpn_notebook name)
  add_executable(${name} ${name}.cc)
  target_link_libraries(${name} PRIVATE hpn::hpn hpn_compile_options)
endfunction()

hpn_notebook(hello_posterior)
add_test(NAME notebook_hello_posterior COMMAND hello_posterior --out ${CMAKE_CURRENT_BINARY_DIR}/hello_posterior_report)
set_tests_properties(notebook_hello_posterior PROPERTIES LABELS notebook)
