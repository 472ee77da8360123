add_executable(stability main.cpp fitting_extremes.cpp)
target_link_libraries(stability PRIVATE pdmls_cvode)
