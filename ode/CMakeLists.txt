# hpn_ode: batched ODE integration with SUNDIALS CVODES, below the models (a flow's
# sampling and exact log-density are models; the integrator they call is here).
add_library(hpn_ode cvode_integrator.cc)
add_library(hpn::ode ALIAS hpn_ode)
target_link_libraries(hpn_ode
  PUBLIC hpn
  PRIVATE SUNDIALS::cvodes SUNDIALS::nvecserial SUNDIALS::sunlinsolspgmr SUNDIALS::sunnonlinsolfixedpoint
    $<BUILD_INTERFACE:hpn_compile_options>)
