# A tiny program that uses an INSTALLED qaview, the way another robot project does:
#   cmake -S examples/embed -B build-embed -DCMAKE_PREFIX_PATH=<qaview install prefix>
#   cmake --build build-embed && build-embed/qaview-embed [world.yaml]
cmake_minimum_required(VERSION 3.20)
project(qaview_embed LANGUAGES CXX)

find_package(qaview REQUIRED)

add_executable(qaview-embed main.cpp)
target_link_libraries(qaview-embed PRIVATE qaview::qaview)
target_compile_features(qaview-embed PRIVATE cxx_std_20)
