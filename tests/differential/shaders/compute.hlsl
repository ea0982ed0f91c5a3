// A compute shader writing a UAV texture: every thread writes its texel from its IDs and from
// an order-independent groupshared sum (InterlockedAdd, then a barrier); a draw shows the
// texture with Load.
RWTexture2D<float4> image : register(u1);   // u1: this file also holds a pixel shader (X4509)
groupshared uint group_sum;

[numthreads(8, 8, 1)]
void CSMain(uint3 id : SV_DispatchThreadID, uint3 gid : SV_GroupID, uint index : SV_GroupIndex)
{
    if (index == 0)
        group_sum = 0;
    GroupMemoryBarrierWithGroupSync();
    InterlockedAdd(group_sum, (id.x * 3 + id.y * 5) & 15);
    GroupMemoryBarrierWithGroupSync();
    float checker = ((gid.x + gid.y) & 1) ? 1.0 : 0.25;
    image[id.xy] = float4((id.x & 7) / 7.0, (id.y & 15) / 15.0, group_sum / 960.0, checker);
}

#include "common.hlsl"

Texture2D<float4> shown : register(t0);

float4 PSShow(float4 pos : SV_Position) : SV_Target
{
    float4 c = shown.Load(int3(pos.xy, 0));
    return float4(c.rgb * c.a, 1.0);
}
