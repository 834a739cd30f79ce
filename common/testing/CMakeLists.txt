# teleop::alloc_guard: the allocation guard every no-allocation test links
# (testing/alloc_guard.hpp). An object library: its replacement of the global operator new
# is linked into the test binary whether or not the test names a symbol of it.
add_library(teleop_alloc_guard OBJECT alloc_guard.cpp)
teleop_include_root(teleop_alloc_guard testing PUBLIC)
target_compile_options(teleop_alloc_guard PRIVATE ${TELEOP_WARNINGS})
add_library(teleop::alloc_guard ALIAS teleop_alloc_guard)
