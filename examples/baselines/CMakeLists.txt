# The paper's CNN baseline (docs/cnn-baseline.md): the only part of liex that uses LibTorch, built
# when LIEX_WITH_CNN is ON. cnn_baseline.cpp is the one translation unit that includes torch; the
# header it implements (cnn_baseline.hpp) is plain C++/Eigen, so the species programs and tests that
# use it compile without torch headers.
add_library(liex_cnn_baseline STATIC cnn_baseline.cpp)
target_include_directories(liex_cnn_baseline PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
# The torch target is imported, so its headers are included as system headers: warnings from them are
# suppressed while our own code is compiled with liex's warning flags (and -Werror with LIEX_WERROR).
target_link_libraries(liex_cnn_baseline PUBLIC liex::liex PRIVATE ${TORCH_LIBRARIES} liex_dev_flags)
target_compile_features(liex_cnn_baseline PUBLIC cxx_std_20)
# (the torch target carries TORCH_CXX_FLAGS, -D_GLIBCXX_USE_CXX11_ABI=1, as its compile options)
