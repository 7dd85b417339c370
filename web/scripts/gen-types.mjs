// TypeScript types from the JSON schemas the server is tested against (../schema/*.schema.json),
// so the page is type-checked against what C++ writes: a renamed field fails the build.
// Writes src/generated/<file>.ts; run by scripts/build.mjs (or alone: node scripts/gen-types.mjs).
import { mkdirSync, readFileSync, readdirSync, writeFileSync } from 'node:fs';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';

const webDir = resolve(dirname(fileURLToPath(import.meta.url)), '..');
const schemaDir = join(webDir, '..', 'schema');
const outDir = join(webDir, 'src', 'generated');

const pascal = (name) => name.replace(/(^|[_\-.\s]+)([a-zA-Z0-9])/g, (_, __, c) => c.toUpperCase());
const moduleName = (file) => file.replace(/\.schema\.json$/, '');

// The file's own type is named after the file: step_snapshot.schema.json -> StepSnapshot.
function rootName(file) {
  return pascal(moduleName(file));
}

// One schema node as a TypeScript type; imports collects the types other files provide.
function tsType(node, ctx) {
  if (node === true || node === undefined) return 'unknown';
  if (node.$ref) return refType(node.$ref, ctx);
  if (node.const !== undefined) return JSON.stringify(node.const);
  if (node.enum) return node.enum.map((v) => JSON.stringify(v)).join(' | ');
  for (const key of ['oneOf', 'anyOf']) if (node[key]) return node[key].map((n) => `(${tsType(n, ctx)})`).join(' | ');
  const types = Array.isArray(node.type) ? node.type : node.type ? [node.type] : [];
  if (types.length === 0) return node.properties ? objectType(node, ctx) : 'unknown';
  return types.map((t) => scalarOrCompound(t, node, ctx)).join(' | ');
}

function scalarOrCompound(type, node, ctx) {
  switch (type) {
    case 'integer':
    case 'number': return 'number';
    case 'string': return 'string';
    case 'boolean': return 'boolean';
    case 'null': return 'null';
    case 'array':
      if (node.prefixItems) return `[${node.prefixItems.map((n) => tsType(n, ctx)).join(', ')}]`;
      return `Array<${tsType(node.items, ctx)}>`;
    case 'object': return objectType(node, ctx);
    default: throw new Error(`${ctx.file}: unknown type "${type}"`);
  }
}

function objectType(node, ctx) {
  const required = new Set(node.required ?? []);
  const fields = Object.entries(node.properties ?? {}).map(
    ([name, sub]) => `${JSON.stringify(name)}${required.has(name) ? '' : '?'}: ${tsType(sub, ctx)};`);
  const extra = node.additionalProperties;
  if (extra && extra !== false && typeof extra === 'object') fields.push(`[key: string]: ${tsType(extra, ctx)};`);
  else if (extra === true || (extra === undefined && !node.properties)) fields.push('[key: string]: unknown;');
  return `{ ${fields.join(' ')} }`;
}

function refType(ref, ctx) {
  const [file, pointer] = ref.split('#');
  const defName = pointer ? pointer.replace(/^\/\$defs\//, '') : null;
  if (!file) return defName ? pascal(defName) : ctx.root;
  const other = ctx.schemas.get(file);
  if (!other) throw new Error(`${ctx.file}: $ref to unknown schema file ${file}`);
  const name = defName ? pascal(defName) : rootName(file);
  ctx.imports.add(`import type { ${name} } from './${moduleName(file)}';`);
  return name;
}

export function generateTypes() {
  const files = readdirSync(schemaDir).filter((f) => f.endsWith('.schema.json')).sort();
  const schemas = new Map(files.map((f) => [f, JSON.parse(readFileSync(join(schemaDir, f), 'utf8'))]));
  mkdirSync(outDir, { recursive: true });
  for (const [file, schema] of schemas) {
    const ctx = { file, schemas, imports: new Set(), root: rootName(file) };
    const body = [`export type ${ctx.root} = ${tsType(schema, ctx)};`];
    for (const [name, def] of Object.entries(schema.$defs ?? {})) body.push(`export type ${pascal(name)} = ${tsType(def, ctx)};`);
    const text = [`// Generated from schema/${file} by scripts/gen-types.mjs: do not edit.`, ...ctx.imports, ...body, ''].join('\n');
    writeFileSync(join(outDir, `${moduleName(file)}.ts`), text);
  }
  return files.length;
}

if (import.meta.url === `file://${process.argv[1]}`) console.log(`gen-types: ${generateTypes()} schema files`);
