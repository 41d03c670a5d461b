rheo_add_test(test_store SOURCES test_store.cpp test_store_columns.cpp test_table.cpp test_forcelog_io.cpp test_read_only.cpp
  LIBS rheo::store rheo::forcelog rheo::profile SQLiteCpp SQLite::SQLite3 nlohmann_json::nlohmann_json)
