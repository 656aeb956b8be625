#version 300 es
// Linear blend skinning (LBS), 4 influences per vertex: GLSL ES 3.0 (WebGL2).
// This file is the shader the course's WebGL view runs and its browser test reads back (dqwalk.shaders).
//
// Bones: the skinning matrix of bone k, joint world x inverse bind, column-vector convention (p' = M p);
// WebGL's uniformMatrix4fv takes it column by column (dqwalk.engine.pack_matrices).
precision highp float;
precision highp int;

#define MAX_BONES 32

uniform mat4 u_bones[MAX_BONES];
uniform mat4 u_view_proj;

// -- include skin_io.glsl --

// -- begin core --
// The blended matrix: not rigid in general (the candy wrapper is its rotation part shrinking).
mat4 lbs_matrix(uvec4 j, vec4 w) {
    return w.x * u_bones[j.x] + w.y * u_bones[j.y] + w.z * u_bones[j.z] + w.w * u_bones[j.w];
}

// Normals: the blended matrix is not a rotation, so normals take its cofactor matrix, det M times the inverse
// transpose, whose columns are cross products of M's columns c0, c1, c2; normalize fixes the length afterwards.
vec3 lbs_normal(vec3 c0, vec3 c1, vec3 c2, vec3 n) {
    return n.x * cross(c1, c2) + n.y * cross(c2, c0) + n.z * cross(c0, c1);
}
// -- end core --

void main() {
    mat4 m = lbs_matrix(a_joints, a_weights);
    v_position = (m * vec4(a_position, 1.0)).xyz;
    v_normal = normalize(lbs_normal(m[0].xyz, m[1].xyz, m[2].xyz, a_normal));
    v_tangent = vec4(normalize(mat3(m) * a_tangent.xyz), a_tangent.w);   // tangents move with the surface: M itself
    gl_Position = u_view_proj * vec4(v_position, 1.0);
}
