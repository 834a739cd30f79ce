# An out-of-tree haptic driver plugin: a scripted device that moves the handle along one axis.
# Built against an installed teleop (the SDK: <teleop/driver_abi.h>), as a user's driver is:
#   cmake -S examples/haptic_plugin -B build-plugin -DCMAKE_PREFIX_PATH=<teleop prefix>
#   cmake --build build-plugin
# then `haptic: {backend: plugin, plugin: {path: build-plugin/libscripted_haptic.so, config: {...}}}`.
cmake_minimum_required(VERSION 3.16)
project(scripted_haptic_plugin LANGUAGES CXX)

find_package(teleop 0.1 CONFIG REQUIRED)
find_package(yaml-cpp REQUIRED)  # the plugin parses its own config subtree

add_library(scripted_haptic MODULE scripted_haptic.cpp)
target_compile_features(scripted_haptic PRIVATE cxx_std_17)
target_link_libraries(scripted_haptic PRIVATE teleop::driver_abi yaml-cpp)
