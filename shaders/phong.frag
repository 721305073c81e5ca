#version 330 core
// Phong shading (ambient + diffuse + specular) from one directional key light and a
// headlight at the camera, so faces turned away from the key light are never black.
// Writes three render targets of one framebuffer (MRT): color, metric depth and label.

in vec3 p_CV;  // surface point in the camera optical frame C, m
in vec3 n_C;
in vec2 uv_V;

uniform vec4 rgba;              // base color and opacity (a < 1: blended)
uniform bool use_texture;       // take the base color from texture_rgb instead
uniform sampler2D texture_rgb;  // diffuse texture, unit 0
uniform uint label;             // object label, 0 = none
uniform vec3 light_dir_C;       // key light direction in C (pointing from the light)
uniform float ambient;          // ambient share, 0..1

layout(location = 0) out vec4 color_out;
layout(location = 1) out float depth_m_out;  // z of the surface point in C, m
layout(location = 2) out uint label_out;

const float kKeyShare = 0.7;        // of the non-ambient light; the headlight has the rest
const float kSpecular = 0.25;
const float kShininess = 32.0;

void main() {
  vec3 base = use_texture ? texture(texture_rgb, uv_V).rgb : rgba.rgb;
  vec3 to_eye_C = normalize(-p_CV);
  vec3 normal_C = normalize(n_C);
  // Two-sided: a face seen from behind is lit as its front (meshes from files are often open
  // or inconsistently wound).
  if (dot(normal_C, to_eye_C) < 0.0) normal_C = -normal_C;
  vec3 to_light_C = normalize(-light_dir_C);
  float key = max(dot(normal_C, to_light_C), 0.0);
  float head = max(dot(normal_C, to_eye_C), 0.0);
  float diffuse = (1.0 - ambient) * (kKeyShare * key + (1.0 - kKeyShare) * head);
  vec3 half_C = normalize(to_light_C + to_eye_C);
  float specular = key > 0.0 ? kSpecular * pow(max(dot(normal_C, half_C), 0.0), kShininess) : 0.0;
  color_out = vec4(min(base * (ambient + diffuse) + vec3(specular), vec3(1.0)), rgba.a);
  depth_m_out = p_CV.z;
  label_out = label;
}
