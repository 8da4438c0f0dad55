# The simulation's compiled kernels, a nanobind module installed as xabsl.sim._kernels.
# Included from runtime_cpp/CMakeLists.txt when the Python modules are built.
nanobind_add_module(_kernels NB_STATIC NOMINSIZE
  module.cpp perception.cpp modeling.cpp rbpf.cpp motion.cpp physics.cpp)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(_kernels PRIVATE -O3 -Wall -Wextra)
endif()
target_link_libraries(_kernels PRIVATE ${CMAKE_DL_LIBS})
install(TARGETS _kernels LIBRARY DESTINATION xabsl/sim)
