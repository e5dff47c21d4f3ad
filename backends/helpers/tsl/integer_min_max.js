// min, max and clamp of integers: three.js's MathNode takes them; @types/three 0.187 types them
// for float operands only (its own "TODO Allow int/uint"), so each integer signature the module uses
// is declared on an alias of three's function (a cast through unknown: the two types are unrelated).
