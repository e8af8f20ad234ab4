// Independent reader for tests/core/test_parquet_writer.cpp: reads a Parquet
// file with DuckDB (not our code) and prints one JSON object on stdout:
//   columns:  [{name, type}]            DuckDB's view of the schema
//   rows:     [[value, ...], ...]       every row, in file order
//   schema:   parquet_schema() rows     physical/logical/converted types, repetition
//   metadata: parquet_metadata() rows   one per row group and column: statistics, counts
//   file:     parquet_file_metadata()   created_by, num_rows, num_row_groups, version
//   kv:       parquet_kv_metadata()     key/value pairs as UTF-8 text
// Numbers are printed as strings (String(x), "-0", "NaN", "Infinity", BigInt
// digits) so the C++ side can compare them exactly; JSON numbers lose -0, NaN,
// the infinities and int64 precision.
//
// Usage: node read_parquet.mjs FILE.parquet    (npm ci in this folder first)
import { DuckDBInstance, DuckDBListValue, DuckDBBlobValue } from '@duckdb/node-api';

function toJson(value) {
  if (value === null || value === undefined) return null;
  if (typeof value === 'bigint') return value.toString();
  if (typeof value === 'number') return Object.is(value, -0) ? '-0' : String(value);
  if (typeof value === 'boolean' || typeof value === 'string') return value;
  if (value instanceof DuckDBListValue) return value.items.map(toJson);
  if (value instanceof DuckDBBlobValue) return Buffer.from(value.bytes).toString('utf8');
  return String(value);
}

async function query(connection, sql) {
  const reader = await connection.runAndReadAll(sql);
  const names = reader.columnNames();
  const types = reader.columnTypes().map((t) => t.toString());
  const rows = reader.getRows().map((row) => row.map(toJson));
  return { names, types, rows };
}

function asObjects(result) {
  return result.rows.map((row) => Object.fromEntries(row.map((v, i) => [result.names[i], v])));
}

async function main() {
  const file = process.argv[2];
  if (!file) {
    process.stderr.write('usage: node read_parquet.mjs FILE.parquet\n');
    process.exit(2);
  }
  const literal = `'${file.replaceAll("'", "''")}'`;
  const instance = await DuckDBInstance.create(':memory:');
  const connection = await instance.connect();
  const data = await query(connection, `SELECT * FROM read_parquet(${literal})`);
  const out = {
    columns: data.names.map((name, i) => ({ name, type: data.types[i] })),
    rows: data.rows,
    schema: asObjects(await query(connection, `SELECT * FROM parquet_schema(${literal})`)),
    metadata: asObjects(await query(connection, `SELECT * FROM parquet_metadata(${literal})`)),
    file: asObjects(await query(connection, `SELECT * FROM parquet_file_metadata(${literal})`)),
    kv: asObjects(await query(connection, `SELECT * FROM parquet_kv_metadata(${literal})`)),
  };
  process.stdout.write(JSON.stringify(out));
  process.stdout.write('\n');
}

main().catch((error) => {
  process.stderr.write(`read_parquet.mjs: ${error.message ?? error}\n`);
  process.exit(1);
});
