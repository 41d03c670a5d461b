// The table machinery of store/table.hpp on a small table of its own, including the path no
// released table has taken yet: a column added by a later migration (ALTER TABLE ADD COLUMN).
#include <SQLiteCpp/SQLiteCpp.h>

#include <catch2/catch.hpp>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "store/columns.hpp"
#include "store/schema.hpp"
#include "store/table.hpp"

using namespace rheo::store::detail;

namespace {

struct Sample {
  std::int64_t id = 0;
  std::string label{};
  double mass_g = 0;
  std::optional<double> temperature_c{};  // added by migration 2
  bool operator==(const Sample&) const = default;
};

constexpr Column<Sample> sample_columns[] = {
    assigned_id<&Sample::id>(),
    key("jar_id", "INTEGER NOT NULL"),
    column<&Sample::label>("label", "TEXT NOT NULL CHECK (label <> '')"),
    column<&Sample::mass_g>("mass_g", "REAL NOT NULL"),
    constraint("UNIQUE (jar_id, label)"),
    column<&Sample::temperature_c>("temperature_c", "REAL", 2),
};
constexpr Table<Sample> samples_table{"samples", sample_columns};
static_assert(member_count<Sample>() == 4);
static_assert(members_read(samples_table) == 4);

}  // namespace

TEST_CASE("a table description gives its CREATE TABLE, its later columns, and its INSERT and SELECT lists", "[store]") {
  CHECK(create_table_sql(samples_table) ==
        "CREATE TABLE samples (\n"
        "  id INTEGER PRIMARY KEY,\n"
        "  jar_id INTEGER NOT NULL,\n"
        "  label TEXT NOT NULL CHECK (label <> ''),\n"
        "  mass_g REAL NOT NULL,\n"
        "  UNIQUE (jar_id, label)\n"
        ");\n");
  CHECK(add_columns_sql(samples_table, 1).empty());
  CHECK(add_columns_sql(samples_table, 2) == "ALTER TABLE samples ADD COLUMN temperature_c REAL;\n");
  CHECK(insert_sql(samples_table, {"jar_id"}) ==
        "INSERT INTO samples (jar_id, label, mass_g, temperature_c) VALUES (?1, ?2, ?3, ?4)");
  CHECK(read_columns(samples_table, "s.") == "s.id, s.label, s.mass_g, s.temperature_c");
}

TEST_CASE("a column added by a later migration reads NULL in old rows and round trips in new ones", "[store]") {
  SQLite::Database db(":memory:", SQLite::OPEN_READWRITE | SQLite::OPEN_CREATE);
  db.exec(create_table_sql(samples_table));
  db.exec("INSERT INTO samples (jar_id, label, mass_g) VALUES (7, 'before', 12.5)");  // a row of version 1
  db.exec(add_columns_sql(samples_table, 2));

  const Sample after{.label = "after", .mass_g = 40.25, .temperature_c = -3.5};
  SQLite::Statement insert(db, insert_sql(samples_table, {"jar_id"}));
  insert.bind(1, std::int64_t{7});
  CHECK(bind_members(insert, 2, samples_table, after) == 5);
  insert.exec();

  SQLite::Statement select(db, "SELECT " + read_columns(samples_table) + ", jar_id FROM samples ORDER BY id");
  std::vector<Sample> rows;
  while (select.executeStep()) {
    const int next = read_members(select, 0, samples_table, rows.emplace_back());
    CHECK(select.getColumn(next).getInt64() == 7);
  }
  REQUIRE(rows.size() == 2);
  CHECK(rows[0] == Sample{.id = 1, .label = "before", .mass_g = 12.5, .temperature_c = std::nullopt});
  CHECK(rows[1] == Sample{.id = 2, .label = "after", .mass_g = 40.25, .temperature_c = -3.5});
}

TEST_CASE("every column of the store's tables is made with its table or by a migration that exists", "[store]") {
  const auto steps = migrations();
  for (std::size_t i = 0; i < steps.size(); ++i) {
    CHECK(steps[i].version == static_cast<int>(i) + 1);  // migrate() applies them in this order
  }
  std::size_t columns_seen = 0;
  for_each_table([&](const auto& table) {
    for (const auto& c : table.columns) {
      INFO(table.name << "." << c.name << " since " << c.since);
      ++columns_seen;
      if (c.since == 0) continue;  // made with its table
      REQUIRE(c.since >= 1);
      REQUIRE(c.since <= current_schema_version());  // else no store would ever get it
      CHECK(steps[static_cast<std::size_t>(c.since - 1)].sql.find("ADD COLUMN " + std::string(c.name)) !=
            std::string::npos);
    }
  });
  CHECK(columns_seen >= 98);  // the eleven tables as released: lines are only ever added
}
