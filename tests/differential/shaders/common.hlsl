// What the part-2 shaders share: a coloured vertex placed as given (NDC, or world space for a
// geometry shader to project) or from render-target pixels, and the full-window triangle.
struct ColorVertex
{
    float3 pos : POSITION;
    float4 color : COLOR;
};

struct ColorOut
{
    float4 pos : SV_Position;
    float4 color : COLOR;
};

ColorOut VSWorld(ColorVertex v)
{
    ColorOut o;
    o.pos = float4(v.pos, 1.0);
    o.color = v.color;
    return o;
}

// x right, y down in pixels of a `target`-sized render target, plus a depth
ColorOut pixel_vertex(ColorVertex v, float2 target)
{
    ColorOut o;
    o.pos = float4(v.pos.x / target.x * 2.0 - 1.0, 1.0 - v.pos.y / target.y * 2.0, v.pos.z, 1.0);
    o.color = v.color;
    return o;
}

// a coloured vertex for one slice of an array render target (geometry-shader output)
struct LayeredOut
{
    float4 pos : SV_Position;
    float4 color : COLOR;
    uint slice : SV_RenderTargetArrayIndex;
};

struct ScreenOut
{
    float4 pos : SV_Position;
    float2 uv : TEXCOORD0;     // 0..1 over the window (top-left 0, 0)
};

// A triangle covering the window, from SV_VertexID alone (no vertex buffer, vertex_count 3)
ScreenOut VSScreen(uint id : SV_VertexID)
{
    ScreenOut o;
    float2 uv = float2((id << 1) & 2, id & 2);
    o.pos = float4(uv.x * 2.0 - 1.0, 1.0 - uv.y * 2.0, 0.5, 1.0);
    o.uv = uv;
    return o;
}
