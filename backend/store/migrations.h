#pragma once
/** @file Schema migrations: each module owns an ordered list of versioned SQL scripts. */

#include <string>
#include <vector>

namespace tandem::store {

/**
 * One schema change. Migrations are keyed by (module, version): each module numbers its own
 * from 1 upwards, so modules never coordinate numbers. Open() applies every migration not yet
 * recorded in `schema_migrations`, each in its own transaction, modules in the order given
 * and versions ascending within a module. A migration, once released, never changes: a later
 * change is a new version.
 */
struct Migration {
  std::string module;  ///< owner, e.g. "store", "grasp"; [a-z0-9_]+
  int version = 0;     ///< 1, 2, ... within the module
  std::string name;    ///< short description, e.g. "create sessions, snapshots, requests"
  std::string sql;     ///< one or more statements, run with sqlite3_exec
};

/**
 * The store's own tables (module "store"): sessions, snapshots, requests.
 * A later module adds its tables the same way, e.g. in grasp/grasp_store.cc:
 * @code
 *   std::vector<store::Migration> GraspMigrations() {
 *     return {{"grasp", 1, "create training_examples",
 *              "CREATE TABLE training_examples (id INTEGER PRIMARY KEY, ...);"}};
 *   }
 * @endcode
 * and app passes them in StoreParams::migrations.
 */
std::vector<Migration> CoreMigrations();

}  // namespace tandem::store
