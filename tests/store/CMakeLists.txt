tandem_add_test(store_test LABELS unit
  SOURCES store_test.cc
  # SQLite::SQLite3: the test checks the file's journal mode through a raw connection.
  LIBS tandem::store SQLite::SQLite3)

# Issue 11: the typed table API every module's records use (append, list, page, get).
tandem_add_test(table_test LABELS unit
  SOURCES table_test.cc
  # SQLite::SQLite3: the test writes rows as an older build did, through a raw connection.
  LIBS tandem::store SQLite::SQLite3)
