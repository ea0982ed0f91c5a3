// A shadow map read with a comparison sampler: pass 1 renders depth from the light (no pixel
// shader), pass 2 draws the scene and filters 3x3 SampleCmpLevelZero taps (PCF; each tap is
// itself a bilinear comparison with a linear comparison filter).
cbuffer Matrices : register(b0)
{
    float4x4 light_vp;
    float4x4 camera_vp;
    float4 shadow;        // x: texel size (1 / shadow-map size), y: depth bias
};

struct SceneIn
{
    float3 pos : POSITION;
    float4 color : COLOR;
};

float4 VSLight(SceneIn v) : SV_Position
{
    return mul(float4(v.pos, 1.0), light_vp);
}

struct SceneOut
{
    float4 pos : SV_Position;
    float4 color : COLOR;
    float4 light_pos : TEXCOORD0;
};

SceneOut VSScene(SceneIn v)
{
    SceneOut o;
    o.pos = mul(float4(v.pos, 1.0), camera_vp);
    o.light_pos = mul(float4(v.pos, 1.0), light_vp);
    o.color = v.color;
    return o;
}

Texture2D<float> shadow_map : register(t0);
SamplerComparisonState shadow_sampler : register(s0);

float4 PSScene(SceneOut i) : SV_Target
{
    float3 p = i.light_pos.xyz / i.light_pos.w;
    float2 uv = float2(p.x * 0.5 + 0.5, 0.5 - p.y * 0.5);
    float lit = 0.0;
    [unroll]
    for (int y = -1; y <= 1; ++y)
    {
        [unroll]
        for (int x = -1; x <= 1; ++x)
        {
            lit += shadow_map.SampleCmpLevelZero(shadow_sampler, uv + float2(x, y) * shadow.x,
                                                 p.z - shadow.y);
        }
    }
    lit /= 9.0;
    return float4(i.color.rgb * (0.35 + 0.65 * lit), 1.0);
}
