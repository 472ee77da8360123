find_package(GTest REQUIRED)
include(GoogleTest)

# One test binary: every tests/unit/*.cpp file (they mirror lib/include/pdmls/).
file(GLOB_RECURSE UNIT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*.cpp)
add_executable(pdmls_unit_tests ${UNIT_SOURCES})
target_link_libraries(pdmls_unit_tests PRIVATE pdmls pdmls_cvode GTest::gtest GTest::gtest_main)
gtest_discover_tests(pdmls_unit_tests DISCOVERY_TIMEOUT 60)
