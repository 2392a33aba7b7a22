function(vistf_warnings target)
  if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wno-missing-field-initializers)
    if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
      # GCC 12 false positives: "maybe-uninitialized" inside Eigen's AVX-512 kernels
      # (-march=native), and "restrict" / "stringop-overflow" / "array-bounds" inside
      # char_traits on std::string concatenation (GCC bug 105329). ASan/UBSan fuzzing covers
      # the real bounds errors these would catch.
      target_compile_options(${target} PRIVATE -Wno-maybe-uninitialized -Wno-restrict -Wno-stringop-overflow -Wno-array-bounds)
    endif()
  endif()
endfunction()
