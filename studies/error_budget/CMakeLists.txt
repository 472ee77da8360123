add_executable(error_budget main.cpp scaling.cpp)
target_link_libraries(error_budget PRIVATE pdmls_cvode)
