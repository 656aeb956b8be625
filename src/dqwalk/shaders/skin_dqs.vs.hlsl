// Dual quaternion skinning (DQS, Kavan et al. 2007), 4 influences per vertex: HLSL (Direct3D 11/12, vs_5_0).
// The listing beside skin_dqs.vert.glsl. Its core (from "begin core" to "end core") has one source, that GLSL
// file: dqwalk.widgets.gpu.shader_source writes it in with HLSL's type names, so it is the code the
// browser test runs.
//
// Bones: the skinning dual quaternion of bone k as two float4 in (x, y, z, w) order, the order of XMVECTOR and
// XMFLOAT4: BoneReal[k] = rotation r, BoneDual[k] = 1/2 t r (dqwalk.engine.pack_dual_quaternions).
#define MAX_BONES 32

cbuffer Bones : register(b0)
{
    float4 BoneReal[MAX_BONES];
    float4 BoneDual[MAX_BONES];
};

cbuffer Camera : register(b1)
{
    float4x4 ViewProj;      // column-vector convention: mul(ViewProj, p); see skin_lbs.vs.hlsl on the layout
};

// -- include skin_io.hlsl --

// -- core of skin_dqs.vert.glsl --

VSOut main(VSIn v)
{
    VSOut o;
    float4 b0, b1;
    dqs_blend(v.Joints, v.Weights, b0, b1);
    o.Position = dqs_point(b0, b1, v.Position);
    o.Normal = normalize(dqs_vector(b0, v.Normal));
    o.Tangent = float4(normalize(dqs_vector(b0, v.Tangent.xyz)), v.Tangent.w);
    o.Clip = mul(ViewProj, float4(o.Position, 1.0));
    return o;
}
