#pragma once
// The store's tables, as a list of migrations: migration k takes a database from version k-1 to
// version k. A new layout is a new entry at the end; what a released entry makes is never changed
// (the record tables' columns are in store/columns.hpp; a column added later names the migration
// that adds it). test_store_columns compares a new store's schema with one rheo already wrote.
#include <span>
#include <string>

namespace rheo::store::detail {

struct Migration {
  int version;              // the schema version after this step
  const char* description;  // recorded in schema_history
  std::string sql;          // DDL only: no values, so nothing to bind
};

std::span<const Migration> migrations();
int current_schema_version();

}  // namespace rheo::store::detail
