// Geometry-shader scenes.  Thick lines: the vertex shader the book's section 2.7 GS
// (tutorials/book/listings/ch2_07_gs_thick_line.hlsl, used unchanged) expects: NDC positions,
// a colour and a half width (PSIZE0) per vertex.  Point sprites: each point becomes a
// camera-facing square of `sprite.x` pixels with a round cut-out.
#include "common.hlsl"

cbuffer Frame : register(b0)
{
    float4 target;   // x, y: render-target width and height in pixels
    float4 sprite;   // x: sprite size in pixels
};

struct ThickIn
{
    float2 position : POSITION;
    float4 color : COLOR0;
    float thick : PSIZE0;
};

struct ThickOut
{
    float4 position : SV_POSITION;
    float4 color : COLOR0;
    float thick : PSIZE0;
};

ThickOut VSThick(ThickIn v)
{
    ThickOut o;
    o.position = float4(v.position, 0.0, 1.0);
    o.color = v.color;
    o.thick = v.thick;
    return o;
}

struct ColorIn
{
    float4 position : SV_POSITION;
    float4 color : COLOR0;
};

float4 PSColor(ColorIn i) : SV_Target
{
    return i.color;
}

// --- point sprites

ColorOut VSPoint(ColorVertex v)
{
    return pixel_vertex(v, target.xy);
}

struct SpriteOut
{
    float4 pos : SV_Position;
    float4 color : COLOR;
    float2 uv : TEXCOORD0;
};

[maxvertexcount(4)]
void GSSprite(point ColorOut p[1], inout TriangleStream<SpriteOut> stream)
{
    float2 half_size = sprite.x / target.xy;   // NDC units per half sprite
    const float2 corners[4] = { float2(-1, 1), float2(1, 1), float2(-1, -1), float2(1, -1) };
    [unroll]
    for (int k = 0; k < 4; ++k)
    {
        SpriteOut o;
        o.pos = float4(p[0].pos.xy + corners[k] * half_size, p[0].pos.zw);
        o.color = p[0].color;
        o.uv = corners[k] * float2(0.5, -0.5) + 0.5;
        stream.Append(o);
    }
}

float4 PSSprite(SpriteOut i) : SV_Target
{
    float2 d = i.uv * 2.0 - 1.0;
    float r2 = dot(d, d);
    clip(1.0 - r2);
    return float4(i.color.rgb * (1.0 - 0.5 * r2), 1.0);
}

// --- adjacency: which vertex is where in a primitive with adjacency (D3D11 and Vulkan agree:
// triangleadj is v0, adjacent, v1, adjacent, v2, adjacent; lineadj is adjacent, v0, v1,
// adjacent).  Each corner takes the colour of the adjacent vertex that follows it.  Only with
// ADJACENCY defined: glslang (11.x) crashes compiling any geometry shader of a file that also
// holds geometry shaders of other input primitive types.
#ifdef ADJACENCY

[maxvertexcount(3)]
void GSTriangleAdj(triangleadj ColorOut v[6], inout TriangleStream<ColorOut> stream)
{
    [unroll]
    for (int k = 0; k < 3; ++k)
    {
        ColorOut o;
        o.pos = v[2 * k].pos;
        o.color = v[2 * k + 1].color;
        stream.Append(o);
    }
}

// The segment v[1] -> v[2] as a 4-pixel-wide quad, its ends coloured by the adjacent vertices.
[maxvertexcount(4)]
void GSLineAdj(lineadj ColorOut v[4], inout TriangleStream<ColorOut> stream)
{
    float2 d = normalize((v[2].pos.xy - v[1].pos.xy) * target.xy);
    float2 n = float2(-d.y, d.x) * 2.0 / target.xy * 2.0;     // 2 pixels either side, in NDC
    const float side[2] = { 1.0, -1.0 };
    [unroll]
    for (int k = 0; k < 4; ++k)
    {
        ColorOut o;
        int end = k / 2;
        o.pos = float4(v[1 + end].pos.xy + n * side[k % 2], v[1 + end].pos.zw);
        o.color = v[end == 0 ? 0 : 3].color;
        stream.Append(o);
    }
}
#endif
