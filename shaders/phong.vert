#version 330 core
// Mesh vertices -> camera optical frame C (x right, y down, z forward, meters) -> GL clip
// space. clip_from_C comes from the pinhole intrinsics; see shaders/README.md.

layout(location = 0) in vec3 p_MV;  // vertex V in the mesh frame M, m
layout(location = 1) in vec3 n_M;   // vertex normal, in M
layout(location = 2) in vec2 uv;    // texture coordinate, v = 0 at the texture's top row

uniform mat4 X_CM;         // pose of the mesh frame M in C (rigid, no scale)
uniform mat4 clip_from_C;  // C -> clip space (w_clip = z_C)

invariant gl_Position;  // the translucent depth pass and color pass must agree exactly

out vec3 p_CV;  // the vertex in C, m
out vec3 n_C;   // its normal in C
out vec2 uv_V;

void main() {
  vec4 p_C = X_CM * vec4(p_MV, 1.0);
  p_CV = p_C.xyz;
  n_C = mat3(X_CM) * n_M;
  uv_V = uv;
  gl_Position = clip_from_C * p_C;
}
