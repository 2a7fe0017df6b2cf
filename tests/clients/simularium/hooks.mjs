// The viewer's ES modules import named exports from lodash, a CommonJS package, which a bundler resolves
// but Node's ES loader cannot: lodash-es (the same functions as ES modules) is given in its place.
export async function resolve(specifier, context, next) {
  if (specifier === "lodash") return next("lodash-es", context);
  return next(specifier, context);
}
