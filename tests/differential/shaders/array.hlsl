// Several render targets that are texture arrays: the GS sends each triangle to the three
// slices (SV_RenderTargetArrayIndex), moved and tinted per slice, and the PS writes both
// targets.  The second draw shows the three slices of target 0 side by side through a
// Texture2DArray, and slice 1 of target 1 through a one-slice array view starting there
// (FirstArraySlice 1: the shader's slice 0 is the resource's slice 1).
#include "common.hlsl"

[maxvertexcount(9)]
void GSSlices(triangle ColorOut tri[3], inout TriangleStream<LayeredOut> stream)
{
    [unroll]
    for (uint s = 0; s < 3; ++s)
    {
        [unroll]
        for (int v = 0; v < 3; ++v)
        {
            LayeredOut o;
            o.pos = tri[v].pos + float4(0.3 * s - 0.3, 0.2 * s - 0.2, 0, 0);
            o.color = tri[v].color * float4(1.0 - 0.3 * s, 0.5 + 0.25 * s, 1.0, 1.0);
            o.slice = s;
            stream.Append(o);
        }
        stream.RestartStrip();
    }
}

struct Targets
{
    float4 first : SV_Target0;
    float4 second : SV_Target1;
};

Targets PSTwo(LayeredOut i)
{
    Targets o;
    o.first = i.color;
    o.second = float4(i.color.bgr * 2.0, 1.0);
    return o;
}

Texture2DArray layers : register(t0);
Texture2DArray one_slice : register(t1);
SamplerState point_sampler : register(s0);

float4 PSShow(ScreenOut i) : SV_Target
{
    float slice = floor(i.uv.x * 3.0);
    float2 uv = float2(frac(i.uv.x * 3.0), i.uv.y * 2.0);
    if (i.uv.y < 0.5)
        return layers.SampleLevel(point_sampler, float3(uv, slice), 0);
    return one_slice.SampleLevel(point_sampler, float3(uv - float2(0, 1), 0), 0) * 0.5;
}
