// Layered rendering into a cube map: the GS sends every triangle to the six faces
// (SV_RenderTargetArrayIndex, as Appendix 7 does) with each face's view-projection; the second
// pass shows the cube unwrapped (longitude/latitude) by sampling it with the direction.
#include "common.hlsl"

cbuffer Faces : register(b1)
{
    float4x4 face_vp[6];
};

[maxvertexcount(18)]
void GSCube(triangle ColorOut tri[3], inout TriangleStream<LayeredOut> stream)
{
    [unroll]
    for (int f = 0; f < 6; ++f)
    {
        [unroll]
        for (int v = 0; v < 3; ++v)
        {
            LayeredOut o;
            o.pos = mul(tri[v].pos, face_vp[f]);
            o.color = tri[v].color * (0.6 + 0.08 * f);
            o.slice = f;
            stream.Append(o);
        }
        stream.RestartStrip();
    }
}

float4 PSFace(LayeredOut i) : SV_Target
{
    return float4(i.color.rgb, 1.0);
}

TextureCube cube_map : register(t0);
SamplerState cube_sampler : register(s0);

float4 PSUnwrap(ScreenOut i) : SV_Target
{
    float phi = i.uv.x * 6.2831853;          // longitude
    float theta = i.uv.y * 3.1415927;        // from +y down to -y
    float3 dir = float3(sin(theta) * cos(phi), cos(theta), sin(theta) * sin(phi));
    return cube_map.SampleLevel(cube_sampler, dir, 0);
}
