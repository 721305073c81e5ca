add_library(tandem_store
  internal_sqlite.cc
  migrations.cc
  store.cc
  table.cc
)
add_library(tandem::store ALIAS tandem_store)
# sqlite3.h is included by internal_sqlite.h, which only the .cc files include: modules keep
# their records through table.h and link no SQLite themselves.
target_link_libraries(tandem_store
  PUBLIC tandem::common
  PRIVATE SQLite::SQLite3)
tandem_target_warnings(tandem_store)
