#version 330 core
// Flat colour with a gentle depth fog towards the background colour.
in vec4 v_color;

uniform vec3 u_fog_color;
uniform float u_fog_near;
uniform float u_fog_far;

out vec4 frag_color;

void main() {
  float depth = 1.0 / gl_FragCoord.w;  // eye-space distance along the view axis
  float fog = clamp((depth - u_fog_near) / (u_fog_far - u_fog_near), 0.0, 1.0);
  frag_color = vec4(mix(v_color.rgb, u_fog_color, fog * 0.85), v_color.a);
}
