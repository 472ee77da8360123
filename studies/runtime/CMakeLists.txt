add_executable(runtime main.cpp runs.cpp)
target_link_libraries(runtime PRIVATE pdmls_cvode)
