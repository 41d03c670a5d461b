# End-to-end tests of the `rheo` command line (they run the built binary).
rheo_add_test(test_cli_reduce SOURCES test_cli_reduce.cpp LIBS nlohmann_json::nlohmann_json)
add_dependencies(test_cli_reduce rheo)
rheo_add_test(test_cli_simulate SOURCES test_cli_simulate.cpp LIBS nlohmann_json::nlohmann_json)
add_dependencies(test_cli_simulate rheo)
rheo_add_test(test_cli_prove SOURCES test_cli_prove.cpp LIBS nlohmann_json::nlohmann_json)
add_dependencies(test_cli_prove rheo)
rheo_add_test(test_cli_diagnose SOURCES test_cli_diagnose.cpp LIBS nlohmann_json::nlohmann_json LABEL slow)
add_dependencies(test_cli_diagnose rheo)
