# A downstream project: links the smoother's VTK module through find_package only.
cmake_minimum_required(VERSION 3.16)
project(HierarchicalCADSmootherConsumer LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(HierarchicalCADSmoother REQUIRED)
add_executable(consumer consumer.cxx)
target_link_libraries(consumer PRIVATE HierarchicalCADSmoother::Filters VTK::CommonDataModel)
