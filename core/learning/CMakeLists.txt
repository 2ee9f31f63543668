# Learning: Transporter networks (LibTorch, only inside policy.cpp and torch_impl/), demonstrations, training,
# evaluation, the paper's results table. Public headers are plain C++.
find_package(Torch REQUIRED)
# oneDNN (Debian libdnnl-dev), the library LibTorch itself runs its CPU convolutions on:
# policy.cpp calls its Winograd kernels directly.
find_path(DNNL_INCLUDE_DIR dnnl.hpp REQUIRED)
find_library(DNNL_LIBRARY dnnl REQUIRED)
add_library(ink_learning
  binary_file.cpp
  heatmap_picture.cpp
  learning_image.cpp
  grasp_yaw.cpp
  demo_dataset.cpp
  trainer.cpp
  evaluator.cpp
  paper_table.cpp
  table_layout.cpp
  training_parameters.cpp
  policy.cpp
  torch_impl/block_cache.cpp
  torch_impl/onednn_conv.cpp
)
add_library(ink::learning ALIAS ink_learning)
target_include_directories(ink_learning PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(ink_learning
  PUBLIC ink_sim ink_perception ink_scene ink_util
  PRIVATE ${TORCH_LIBRARIES} ${DNNL_LIBRARY} nlohmann_json::nlohmann_json ZLIB::ZLIB)
# Torch's exported flags carry -D_GLIBCXX_USE_CXX11_ABI; keep them off our public interface.
target_compile_options(ink_learning PRIVATE ${TORCH_CXX_FLAGS})
target_include_directories(ink_learning PRIVATE ${DNNL_INCLUDE_DIR})
