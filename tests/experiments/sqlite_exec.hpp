#pragma once
// Runs one SQL statement on a database file (tests that damage or age a results store on purpose).
#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <sqlite3.h>

namespace apm::test {

inline void execSql(const std::filesystem::path& path, const std::string& statement) {
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &db), SQLITE_OK);
  char* msg = nullptr;
  const int rc = sqlite3_exec(db, statement.c_str(), nullptr, nullptr, &msg);
  const std::string what = msg ? msg : "";
  sqlite3_free(msg);
  sqlite3_close(db);
  ASSERT_EQ(rc, SQLITE_OK) << what;
}

}  // namespace apm::test
