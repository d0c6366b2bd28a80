# The installed package (frond::motion, include/frond) as a host builds against it.
add_test(NAME install.hosts_build_and_agree_with_trace
         COMMAND ${CMAKE_CURRENT_LIST_DIR}/install_ok.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} $<TARGET_FILE:frond>)
set_tests_properties(install.hosts_build_and_agree_with_trace PROPERTIES LABELS install TIMEOUT 300)
