// An element of a uniformArray: three.js's UniformArrayElementNode has the array's element type;
// @types/three 0.187 declares it as Node<string>, so each element type the module reads has one
// typed read (a cast through unknown, stating the type three.js gives it).
