tandem_add_test(store_test LABELS unit
  SOURCES store_test.cc
  # SQLite::SQLite3: the test checks the file's journal mode through a raw connection.
  LIBS tandem::store SQLite::SQLite3)
