// Linear blend skinning (LBS), 4 influences per vertex: HLSL (Direct3D 11/12, vs_5_0).
// The listing beside skin_lbs.vert.glsl. Its core (from "begin core" to "end core") has one source, that GLSL
// file: dqwalk.widgets.gpu.shader_source writes it in with HLSL's type names, so it is the code the
// browser test runs.
//
// Bones: skinning matrices M = joint world x inverse bind in the column-vector convention, p' = mul(M, p).
// Layout: a DirectXMath XMMATRIX is the transpose X = M^T (row vectors, p' = p X), stored row by row. HLSL's
// default column_major packing reads consecutive float4 as columns, so X's rows become M's columns: upload an
// XMMATRIX unchanged and use mul(M, p), as below. (Microsoft's samples instead call XMMatrixTranspose and write
// mul(p, M): two transposes, the same result. Transposing once too often, or dropping one, gives M^T: the
// inverse rotation and a translation in the wrong place.)
#define MAX_BONES 32

cbuffer Bones : register(b0)
{
    float4x4 Bone[MAX_BONES];
};

cbuffer Camera : register(b1)
{
    float4x4 ViewProj;
};

// -- include skin_io.hlsl --

// -- core of skin_lbs.vert.glsl --

VSOut main(VSIn v)
{
    VSOut o;
    float4x4 m = lbs_matrix(v.Joints, v.Weights);
    o.Position = mul(m, float4(v.Position, 1.0)).xyz;
    o.Normal = normalize(lbs_normal(m._11_21_31, m._12_22_32, m._13_23_33, v.Normal));
    o.Tangent = float4(normalize(mul((float3x3)m, v.Tangent.xyz)), v.Tangent.w);   // tangents move with the surface: M itself
    o.Clip = mul(ViewProj, float4(o.Position, 1.0));
    return o;
}
