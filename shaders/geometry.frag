#version 330 core
// Depth and labels only (no shading), for requests that want no color: the sensor's
// depth-only frames cost less on a CPU rasteriser.

in vec3 p_CV;  // surface point in the camera optical frame C, m

uniform uint label;  // object label, 0 = none

layout(location = 1) out float depth_m_out;  // z of the surface point in C, m
layout(location = 2) out uint label_out;

void main() {
  depth_m_out = p_CV.z;
  label_out = label;
}
