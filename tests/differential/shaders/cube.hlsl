// Layered rendering into a cube map: the GS sends every triangle to the six faces
// (SV_RenderTargetArrayIndex, as Appendix 7 does) with each face's view-projection; the second
// pass shows the cube unwrapped (longitude/latitude) by sampling it with the direction.
cbuffer Faces : register(b1)
{
    float4x4 face_vp[6];
};

struct WorldIn
{
    float3 pos : POSITION;
    float4 color : COLOR;
};

struct WorldOut
{
    float4 pos : SV_Position;
    float4 color : COLOR;
};

WorldOut VSWorld(WorldIn v)
{
    WorldOut o;
    o.pos = float4(v.pos, 1.0);
    o.color = v.color;
    return o;
}

struct FaceOut
{
    float4 pos : SV_Position;
    float4 color : COLOR;
    uint face : SV_RenderTargetArrayIndex;
};

[maxvertexcount(18)]
void GSCube(triangle WorldOut tri[3], inout TriangleStream<FaceOut> stream)
{
    [unroll]
    for (int f = 0; f < 6; ++f)
    {
        [unroll]
        for (int v = 0; v < 3; ++v)
        {
            FaceOut o;
            o.pos = mul(tri[v].pos, face_vp[f]);
            o.color = tri[v].color * (0.6 + 0.08 * f);
            o.face = f;
            stream.Append(o);
        }
        stream.RestartStrip();
    }
}

float4 PSFace(FaceOut i) : SV_Target
{
    return float4(i.color.rgb, 1.0);
}

TextureCube cube_map : register(t0);
SamplerState cube_sampler : register(s0);

struct ScreenOut
{
    float4 pos : SV_Position;
    float2 uv : TEXCOORD0;
};

ScreenOut VSScreen(uint id : SV_VertexID)
{
    ScreenOut o;
    float2 uv = float2((id << 1) & 2, id & 2);
    o.pos = float4(uv.x * 2.0 - 1.0, 1.0 - uv.y * 2.0, 0.5, 1.0);
    o.uv = uv;
    return o;
}

float4 PSUnwrap(ScreenOut i) : SV_Target
{
    float phi = i.uv.x * 6.2831853;          // longitude
    float theta = i.uv.y * 3.1415927;        // from +y down to -y
    float3 dir = float3(sin(theta) * cos(phi), cos(theta), sin(theta) * sin(phi));
    return cube_map.SampleLevel(cube_sampler, dir, 0);
}
