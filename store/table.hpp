#pragma once
// How a record table of the run store is described, and what is built from a description: the
// CREATE TABLE text (schema.cpp), the column lists of INSERT and SELECT, and the binding and
// reading of values (store.cpp). The descriptions themselves are in store/columns.hpp.
#include <SQLiteCpp/Column.h>
#include <SQLiteCpp/Statement.h>

#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>

#include "store/records.hpp"

namespace rheo::store::detail {

// How a member type is held in SQLite. One overload per member type the records use; a record
// member of a new type fails to compile here until it gets one.
inline void bind_value(SQLite::Statement& q, int index, const std::string& value) { q.bind(index, value); }
inline void bind_value(SQLite::Statement& q, int index, double value) { q.bind(index, value); }
inline void bind_value(SQLite::Statement& q, int index, std::int64_t value) { q.bind(index, value); }
inline void bind_value(SQLite::Statement& q, int index, SampleType value) {
  q.bind(index, std::string(to_string(value)));
}
inline void bind_value(SQLite::Statement& q, int index, ExitStatus value) {
  q.bind(index, std::string(to_string(value)));
}
template <typename T>
void bind_value(SQLite::Statement& q, int index, const std::optional<T>& value) {
  if (value) {
    bind_value(q, index, *value);
  } else {
    q.bind(index);  // NULL
  }
}

inline void read_value(const SQLite::Column& c, std::string& value) { value = c.getString(); }
inline void read_value(const SQLite::Column& c, double& value) { value = c.getDouble(); }
inline void read_value(const SQLite::Column& c, std::int64_t& value) { value = c.getInt64(); }
// The tables' CHECK constraints admit only known names; a damaged value reads as the safest one.
inline void read_value(const SQLite::Column& c, SampleType& value) {
  value = sample_type_from_string(c.getString()).value_or(SampleType::text);
}
inline void read_value(const SQLite::Column& c, ExitStatus& value) {
  value = exit_status_from_string(c.getString()).value_or(ExitStatus::failed);
}
template <typename T>
void read_value(const SQLite::Column& c, std::optional<T>& value) {
  if (c.isNull()) {
    value.reset();
  } else {
    read_value(c, value.emplace());
  }
}

enum class Role : std::uint8_t {
  member,       // holds a member of the record: written by INSERT, read by SELECT
  assigned_id,  // INTEGER PRIMARY KEY that SQLite assigns: not written, read into the record
  key,          // not in the record (the owner's id, a position, a payload): the store binds it
  computed,     // no column: an expression that SELECT reads into the record (length(payload))
  constraint,   // a table constraint: only in CREATE TABLE
};

// One line of a CREATE TABLE, or one computed value of a SELECT.
template <typename Record>
struct Column {
  Role role = Role::member;
  std::string_view name{};         // the column name; for `computed`, the SQL expression
  std::string_view declaration{};  // type and column constraints; for `constraint`, its text
  // 0: made with the table. N: added to an existing table by migration N (ALTER TABLE ADD
  // COLUMN, which SQLite allows only with a non-NULL DEFAULT when the column is NOT NULL).
  int since = 0;
  void (*bind)(SQLite::Statement&, int, const Record&) = nullptr;  // role member only
  void (*read)(const SQLite::Column&, Record&) = nullptr;          // member, assigned_id, computed
  const std::string* (*text)(const Record&) = nullptr;             // member held as text
};

template <typename Record, typename T>
Record record_of(T Record::*);  // declared only: names the struct a member pointer belongs to

// A column holding the member `Member` of the record.
template <auto Member>
constexpr auto column(std::string_view name, std::string_view declaration, int since = 0) {
  using Record = decltype(record_of(Member));
  using T = std::remove_cvref_t<decltype(std::declval<const Record&>().*Member)>;
  Column<Record> c{Role::member, name, declaration, since};
  c.bind = [](SQLite::Statement& q, int index, const Record& r) { bind_value(q, index, r.*Member); };
  c.read = [](const SQLite::Column& value, Record& r) { read_value(value, r.*Member); };
  if constexpr (std::is_same_v<T, std::string>) {
    c.text = [](const Record& r) { return &(r.*Member); };
  }
  return c;
}

// `id INTEGER PRIMARY KEY`, read into the member `Member`.
template <auto Member>
constexpr auto assigned_id(std::string_view name = "id") {
  using Record = decltype(record_of(Member));
  Column<Record> c{Role::assigned_id, name, "INTEGER PRIMARY KEY"};
  c.read = [](const SQLite::Column& value, Record& r) { read_value(value, r.*Member); };
  return c;
}

// An expression over the row that SELECT reads into the member `Member`.
template <auto Member>
constexpr auto computed(std::string_view expression) {
  using Record = decltype(record_of(Member));
  Column<Record> c{Role::computed, expression, ""};
  c.read = [](const SQLite::Column& value, Record& r) { read_value(value, r.*Member); };
  return c;
}

// A key column or a table constraint: the same in every table, whatever its record.
struct Untyped {
  Role role;
  std::string_view name, declaration;
  template <typename Record>
  constexpr operator Column<Record>() const {  // implicit, so that a table's list reads as a list
    return Column<Record>{role, name, declaration};
  }
};
constexpr Untyped key(std::string_view name, std::string_view declaration) { return {Role::key, name, declaration}; }
constexpr Untyped constraint(std::string_view text) { return {Role::constraint, "", text}; }

template <typename Record>
struct Table {
  std::string_view name;
  std::span<const Column<Record>> columns;  // in CREATE TABLE order
};

constexpr bool is_written(Role role) { return role == Role::member; }
constexpr bool is_read(Role role) {
  return role == Role::member || role == Role::assigned_id || role == Role::computed;
}

// How many members of the record a table reads back; store/columns.hpp compares it with the
// number the struct has, so that a member without a column does not compile.
template <typename Record>
constexpr std::size_t members_read(const Table<Record>& table) {
  std::size_t n = 0;
  for (const auto& c : table.columns) n += is_read(c.role) ? 1 : 0;
  return n;
}

namespace member_counting {
struct AnyMember {
  template <typename T>
  operator T() const;  // declared only: used in unevaluated initialisers
};
}  // namespace member_counting

// The number of members of an aggregate: the longest brace initialiser it accepts.
template <typename T, typename... Seen>
constexpr std::size_t member_count() {
  if constexpr (requires { T{Seen{}..., member_counting::AnyMember{}}; }) {
    return member_count<T, Seen..., member_counting::AnyMember>();
  } else {
    return sizeof...(Seen);
  }
}

// "CREATE TABLE name (\n  column declaration,\n  ...\n);\n": the columns made with the table,
// laid out as the released schema text was written, so that the text stored in sqlite_schema of
// a new store is the same as in the stores already written.
template <typename Record>
std::string create_table_sql(const Table<Record>& table) {
  std::string sql = "CREATE TABLE " + std::string(table.name) + " (";
  const char* separator = "\n  ";
  for (const auto& c : table.columns) {
    if (c.role == Role::computed || c.since != 0) continue;
    sql += separator;
    separator = ",\n  ";
    if (c.role != Role::constraint) {
      sql += std::string(c.name) + " ";
    }
    sql += c.declaration;
  }
  return sql + "\n);\n";
}

// "ALTER TABLE name ADD COLUMN ..." for every column that migration `version` adds.
template <typename Record>
std::string add_columns_sql(const Table<Record>& table, int version) {
  std::string sql;
  for (const auto& c : table.columns) {
    if (c.since == version && c.role != Role::constraint && c.role != Role::computed) {
      sql += "ALTER TABLE " + std::string(table.name) + " ADD COLUMN " + std::string(c.name) + " " +
             std::string(c.declaration) + ";\n";
    }
  }
  return sql;
}

// "a, b, c": the columns INSERT writes from the record.
template <typename Record>
std::string written_columns(const Table<Record>& table) {
  std::string out;
  for (const auto& c : table.columns) {
    if (!is_written(c.role)) continue;
    out += (out.empty() ? "" : ", ") + std::string(c.name);
  }
  return out;
}

// "p.a, p.b, length(payload)": what SELECT reads into the record, in the order read_members
// takes them. The prefix (a table alias and a dot) is not put before computed expressions.
template <typename Record>
std::string read_columns(const Table<Record>& table, std::string_view prefix = "") {
  std::string out;
  for (const auto& c : table.columns) {
    if (!is_read(c.role)) continue;
    out += out.empty() ? "" : ", ";
    out += (c.role == Role::computed ? std::string() : std::string(prefix)) + std::string(c.name);
  }
  return out;
}

// "?first, ?first+1, ...": numbered parameters, `count` of them.
inline std::string parameters(int first, std::size_t count) {
  std::string out;
  for (std::size_t i = 0; i < count; ++i) {
    out += (i == 0 ? "?" : ", ?") + std::to_string(first + static_cast<int>(i));
  }
  return out;
}

template <typename Record>
std::size_t written_count(const Table<Record>& table) {
  std::size_t n = 0;
  for (const auto& c : table.columns) n += is_written(c.role) ? 1 : 0;
  return n;
}

// "INSERT INTO name (key1, key2, a, b, c) VALUES (?1, ?2, ?3, ?4, ?5)": the keys (bound by the
// caller as parameters 1..k) first, then the record's columns (bind_members from k + 1).
template <typename Record>
std::string insert_sql(const Table<Record>& table, std::initializer_list<std::string_view> keys = {}) {
  std::string names;
  for (auto k : keys) names += std::string(k) + ", ";
  const auto n = keys.size() + written_count(table);
  return "INSERT INTO " + std::string(table.name) + " (" + names + written_columns(table) + ") VALUES (" +
         parameters(1, n) + ")";
}

// Binds the record's columns as parameters first, first + 1, ...; returns the next free one.
template <typename Record>
int bind_members(SQLite::Statement& q, int first, const Table<Record>& table, const Record& record) {
  int index = first;
  for (const auto& c : table.columns) {
    if (is_written(c.role)) c.bind(q, index++, record);
  }
  return index;
}

// Reads result columns first, first + 1, ... (in read_columns order) into the record; returns
// the next unread column.
template <typename Record>
int read_members(const SQLite::Statement& q, int first, const Table<Record>& table, Record& record) {
  int index = first;
  for (const auto& c : table.columns) {
    if (is_read(c.role)) c.read(q.getColumn(index++), record);
  }
  return index;
}

}  // namespace rheo::store::detail
