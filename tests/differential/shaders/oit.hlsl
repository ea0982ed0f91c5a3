// Order-independent transparency on per-pixel linked lists, as the book's Appendix 9 does it
// (tutorials/book/listings/app9_ps_oit_fill.hlsl / _resolve.hlsl): the fill pass appends every
// fragment to its pixel's list (IncrementCounter + InterlockedExchange on the head texture),
// the resolve pass sorts each list far to near and blends it.  The nodes' order in memory
// depends on the order fragments run in, which neither D3D11 nor Vulkan fixes; the resolved
// image does not.
#include "common.hlsl"

cbuffer Frame : register(b0)
{
    float4 target;   // x, y: render-target width and height in pixels
};

struct ListNode
{
    uint packedColor;
    uint depth;
    uint next;
};

globallycoherent RWTexture2D<uint> head_buffer : register(u1);
globallycoherent RWStructuredBuffer<ListNode> fragments : register(u2);

ColorOut VSMain(ColorVertex v)
{
    return pixel_vertex(v, target.xy);
}

uint packColor(float4 color)
{
    return (uint(color.r * 255) << 24) | (uint(color.g * 255) << 16) | (uint(color.b * 255) << 8) | uint(color.a * 255);
}

float4 unpackColor(uint color)
{
    return float4((color >> 24) & 0xff, (color >> 16) & 0xff, (color >> 8) & 0xff, color & 0xff) / 255.0;
}

float4 PSFill(ColorOut i) : SV_Target
{
    uint node = fragments.IncrementCounter();
    uint previous;
    InterlockedExchange(head_buffer[uint2(i.pos.xy)], node, previous);
    ListNode n;
    n.packedColor = packColor(i.color);
    n.depth = f32tof16(i.pos.z);
    n.next = previous;
    fragments[node] = n;
    return float4(0, 0, 0, 0);
}

static const int MAX_FRAGMENTS = 8;

float4 PSResolve(float4 pos : SV_Position) : SV_Target
{
    uint index = head_buffer[uint2(pos.xy)];
    clip(index == 0xffffffff ? -1 : 1);
    uint colors[MAX_FRAGMENTS];
    float depths[MAX_FRAGMENTS];
    int count = 0;
    for (int k = 0; k < MAX_FRAGMENTS; ++k)
    {
        if (index != 0xffffffff)
        {
            colors[count] = fragments[index].packedColor;
            depths[count] = f16tof32(fragments[index].depth);
            count++;
            index = fragments[index].next;
        }
    }
    // insertion sort, farthest first
    for (int a = 1; a < count; ++a)
    {
        uint c = colors[a];
        float d = depths[a];
        int b = a - 1;
        while (b >= 0 && depths[b] < d)
        {
            colors[b + 1] = colors[b];
            depths[b + 1] = depths[b];
            b--;
        }
        colors[b + 1] = c;
        depths[b + 1] = d;
    }
    float3 color = float3(0, 0, 0);
    float alpha = 1.0;
    for (int j = 0; j < count; ++j)
    {
        float4 c = unpackColor(colors[j]);
        alpha *= 1.0 - c.a;
        color = lerp(color, c.rgb, c.a);
    }
    return float4(color, alpha);
}
