#pragma once
// GLSL 3.30 core sources of the preview, specialised by #defines:
// SPECULAR_VERTEX or SPECULAR_PIXEL, FINE_STRUCTURE, DISPLAY_OUTPUT, TOKSVIG
// (specular anti-aliasing: the pixel lobes and the environment's widened by
// the normal map's spread, PreviewSettings::specularAntialiasing), ENVIRONMENT
// (image-based lighting added to the lights, kEnvironment),
// BASIS_MIKKTSPACE (a tangent-space map shaded as Blender, Unreal and glTF
// clients do: the map's normal is taken through the interpolated,
// unnormalised T and N with B = sign * cross(N, T); without it, through the
// interpolated paper frame dU, dV, N_uv), and
// LIGHT_COUNT (1-4): loops of a fixed count unroll, and only the varyings
// the lights need are interpolated (interpolation is costly on llvmpipe).
// The vertex lobes are evaluated analytically; the pixel lobes are read from
// LobeTable.h's table, and the sRGB conversions are polynomials: on llvmpipe
// each pow is ~100 instructions per 8 pixels, and at 640x480 this head's
// ~5-pixel triangles have the fragment shader run on about twice the pixels
// they cover (whole 4x4 blocks), so per-fragment instructions are the frame.
namespace skg::shaders {

inline constexpr const char* kLafortune = R"(
uniform vec3 uCxy[3];
uniform vec3 uCz[3];
uniform vec3 uN[3];
// Lafortune lobes in a frame with z = n; u, v unit vectors toward light and viewer.
vec3 lafortune(vec3 u, vec3 v, vec3 n) {
  float uz = dot(u, n), vz = dot(v, n);
  float xy = dot(u, v) - uz * vz;
  vec3 f = vec3(0.0);
  for (int i = 0; i < 3; ++i) {
    vec3 base = uCxy[i] * xy + uCz[i] * (uz * vz);
    f += mix(vec3(0.0), pow(max(base, vec3(1e-30)), uN[i]), step(vec3(1e-30), base));
  }
  return f;
}
)";

// ACES tone mapping and the sRGB encoding, shared by the head and the environment's background.
inline constexpr const char* kToneMap = R"(
vec3 aces(vec3 x) { return clamp((x * (2.51 * x + 0.03)) / (x * (2.43 * x + 0.59) + 0.14), 0.0, 1.0); }
// sRGB encoding without pow: a degree-5 fit in sqrt(c) of the power segment
// (within 0.09 of an 8-bit level; fitted to minimise the largest error), the
// exact linear segment below 0.0031308. pow is ~100 instructions a channel on llvmpipe.
vec3 srgb(vec3 c) {
  vec3 t = sqrt(c);
  vec3 p = -0.040107205 + t * (1.517893225 + t * (-1.402347353 + t * (2.030545370 + t * (-1.622506946 + t * 0.516845645))));
  return mix(c * 12.92, p, step(vec3(0.0031308), c));
}
// Radiance (after exposure) to what the target stores: tone mapped unless
// uToneMap is 0, then sRGB-encoded for a display or kept linear.
uniform int uToneMap;
vec4 outputColour(vec3 c) {
  if (uToneMap != 0) c = aces(c);
#ifdef DISPLAY_OUTPUT
  return vec4(srgb(clamp(c, 0.0, 1.0)), 1.0);
#else
  return vec4(c, 1.0);
#endif
}
)";

// Image-based lighting (EnvironmentLighting.h): nine SH coefficients of the
// irradiance for the diffuse, and per Lafortune lobe its directional albedo
// (a table over n.v) times the prefiltered cube read along the lobe's peak at
// the level of its exponent; under specular anti-aliasing, the albedo,
// direction and level of the lobe seen through the texel's spread of normals
// (the table's layers, LobeAlbedoTable). Directions go through uEnvRotation
// (object space to the environment's frame).
inline constexpr const char* kEnvironment = R"(
#ifdef ENVIRONMENT
uniform samplerCube uEnvironment;
uniform sampler2D uLobeAlbedo;
uniform vec3 uIrradianceSH[9];
uniform vec3 uLobeShape[3];  // the lobe's green C_xy, green C_z, and its cube level
uniform mat3 uEnvRotation;
uniform float uEnvIntensity;
uniform vec2 uLobeAlbedoCoord;  // n.v to the table's coordinate: scale, offset
uniform vec2 uLobeAlbedoRows;   // the table's layers per lobe, and 1 / its rows (6 x layers)
// The irradiance at N, averaged over normals spread about it: each SH band
// l is scaled by the spread's A_l (a von Mises-Fisher's: band 0 by 1, band 1
// by its mean length |N|, band 2 by 1 - 3 |N| / k); 1 and 1 without a spread.
vec3 environmentDiffuse(vec3 N, float band1, float band2) {
  vec3 n = uEnvRotation * N;
  vec3 e = uIrradianceSH[0] * 0.282095 +
           band1 * (uIrradianceSH[1] * (0.488603 * n.y) + uIrradianceSH[2] * (0.488603 * n.z) + uIrradianceSH[3] * (0.488603 * n.x)) +
           band2 * (uIrradianceSH[4] * (1.092548 * n.x * n.y) + uIrradianceSH[5] * (1.092548 * n.y * n.z) +
                    uIrradianceSH[6] * (0.315392 * (3.0 * n.z * n.z - 1.0)) + uIrradianceSH[7] * (1.092548 * n.x * n.z) +
                    uIrradianceSH[8] * (0.546274 * (n.x * n.x - n.y * n.y)));
  return max(e, vec3(0.0));
}
vec3 environmentSpecular(vec3 N, vec3 V) {
  float vz = clamp(dot(N, V), 0.0, 1.0);
  vec3 vh = V - vz * N;
  vec3 s = vec3(0.0);
  float u = vz * uLobeAlbedoCoord.x + uLobeAlbedoCoord.y;
#if defined(TOKSVIG) && defined(SPECULAR_PIXEL)
  // The lobes seen through the texel's spread of normals (EnvironmentLighting.h,
  // LobeAlbedoTable): each one's albedo, the direction it is read along in the
  // plane of N and V, and the level the directions' spread widens it to.
  float layer = 0.5 + gNormalSpread * (uLobeAlbedoRows.x - 1.0);
  vec3 across = vh / max(length(vh), 1e-6);
#endif
  for (int i = 0; i < 3; ++i) {
#if defined(TOKSVIG) && defined(SPECULAR_PIXEL)
    vec3 a = texture(uLobeAlbedo, vec2(u, (float(i) * uLobeAlbedoRows.x + layer) * uLobeAlbedoRows.y)).rgb;
    vec3 ab = texture(uLobeAlbedo, vec2(u, (float(3 + i) * uLobeAlbedoRows.x + layer) * uLobeAlbedoRows.y)).rgb;
    vec3 d = ab.x * across + ab.y * N;
    float level = uLobeShape[i].z + ab.z;
#else
    vec3 w = uLobeShape[i].x * vh + uLobeShape[i].y * vz * N;
    float wn = dot(w, N);
    // The peak, lifted to just above the horizon when it lies below (cube lookups need no normalising).
    vec3 d = w - wn * N + max(wn, 0.05 * length(w) + 1e-6) * N;
    vec3 a = texture(uLobeAlbedo, vec2(u, (float(i) * uLobeAlbedoRows.x + 0.5) * uLobeAlbedoRows.y)).rgb;
    float level = uLobeShape[i].z;
#endif
    s += a * textureLod(uEnvironment, uEnvRotation * d, level).rgb;
  }
  return s;
}
#endif
)";

// The environment seen behind the head: a full-screen triangle whose rays
// read the cube at a chosen level (a slightly blurred backdrop keeps the eye on the head).
inline constexpr const char* kBackgroundVertex = R"(
out vec2 vNdc;
void main() {
  vec2 p = vec2(gl_VertexID == 1 ? 3.0 : -1.0, gl_VertexID == 2 ? 3.0 : -1.0);
  vNdc = p;
  gl_Position = vec4(p, 1.0, 1.0);
}
)";

inline constexpr const char* kBackgroundFragment = R"(
in vec2 vNdc;
uniform samplerCube uEnvironment;
uniform mat4 uInverseViewProj;
uniform vec3 uCamera;
uniform mat3 uEnvRotation;
uniform float uEnvIntensity;
uniform float uLevel;
uniform float uExposure;
out vec4 fragColor;
void main() {
  vec4 far = uInverseViewProj * vec4(vNdc, 1.0, 1.0);
  vec3 dir = far.xyz / far.w - uCamera;
  vec3 c = textureLod(uEnvironment, uEnvRotation * dir, uLevel).rgb * uEnvIntensity * uExposure;
  fragColor = outputColour(c);
}
)";

// The per-pixel lobes, from the table LobeTable.h describes; with TOKSVIG,
// the mirror lobes from its layers at the normal map's spread (gNormalSpread:
// the map's alpha, the encoded variance NormalVariance.h describes, set by
// main) and the other lobes from a plain table, each with its own cosine
// (PrefilteredLobes.h).
inline constexpr const char* kLobeTable = R"(
uniform float uLobeTableScale;
#ifdef TOKSVIG
uniform sampler3D uLobeTable;       // the mirror lobes' layers
uniform sampler2D uOtherLobeTable;  // the lobes of u.v alone
uniform vec3 uMirrorLobeShape;      // the widest mirror lobe: a, b, n (PrefilteredLobes.h)
uniform vec2 uLobeLayerCoord;  // the encoded variance to the layers' coordinate: scale, offset
uniform sampler2D uDiffuseSpread;       // LobeTable.h's DiffuseSpreadTable
uniform vec2 uDiffuseSpreadCoord;  // N.L to its columns: scale, offset
float gNormalSpread = 0.0;    // the encoded variance
float gNormalVariance = 0.0;  // s2 itself (NormalVariance.h's decoding)
float gMirrorSpread = 0.0;    // the encoded variance the mirror lobes read (set by main)
// NormalVariance.h's encoding of a variance, as the map's alpha holds it.
float encodedVariance(float variance) { return log2(1.0 + variance / NORMAL_VARIANCE_KNEE) / NORMAL_VARIANCE_LOG2_RANGE; }
// The mirror directions spread less across the plane of N and V (by N.V):
// the lobes' layers are read at the narrowed variance (PrefilteredLobes.h, mirrorSpreadVariance).
void setMirrorSpread(float cosNV) {
  float share = gNormalVariance / (1.0 + gNormalVariance) * max(cosNV, 0.0);
  gMirrorSpread = encodedVariance(share / (1.0 - share));
}
// The clamped cosine max(0, n.L) averaged over the texel's spread of
// normals (LobeTable.h's DiffuseSpreadTable): light past the mean normal's
// terminator still reaches the bumps that face it. The diffuse and the
// lobes of u.v alone take it for their cosine.
float spreadCosine(float ndl) {
  return texture(uDiffuseSpread, vec2(ndl * uDiffuseSpreadCoord.x + uDiffuseSpreadCoord.y, gNormalSpread * uLobeLayerCoord.x + uLobeLayerCoord.y)).r;
}
// The lights' lobes times their cosines, given the spread cosine (> 0):
// the mirror lobes take the cosine of the most likely lit normal, between N
// and H (PrefilteredLobes.h, mirrorLobeCosine).
vec3 prefilteredLobes(vec3 u, vec3 v, vec3 n, float spread) {
  float cosine = dot(u, v), mirror = 2.0 * dot(u, n) * dot(v, n) - cosine;
  vec2 at = vec2(cosine, mirror) * uLobeTableScale + 0.5;
  float peak = uMirrorLobeShape.x * cosine + uMirrorLobeShape.y;
  float sharpness = peak > 1e-3 ? 4.0 * uMirrorLobeShape.y * uMirrorLobeShape.z / peak : 0.0;
  vec3 h = u + v;
  h *= inversesqrt(max(dot(h, h), 1e-8));
  vec3 across = cross(u, v);
  across *= inversesqrt(max(dot(across, across), 1e-12));
  float k = (1.0 + gNormalVariance) / max(gNormalVariance, 1e-8), sharpnessAcross = sharpness * max(0.0, 0.5 + 0.5 * cosine);
  vec3 d = h - n, dAcross = dot(d, across) * across;
  vec3 m = n + (sharpness / (k + sharpness)) * (d - dAcross) + (sharpnessAcross / (k + sharpnessAcross)) * dAcross;
  float mirrorCosine = max(0.0, dot(m, u)) * inversesqrt(max(dot(m, m), 1e-20));
  return exp2(texture(uLobeTable, vec3(at, gMirrorSpread * uLobeLayerCoord.x + uLobeLayerCoord.y)).rgb) * mirrorCosine +
         exp2(texture(uOtherLobeTable, at).rgb) * spread;
}
#else
uniform sampler2D uLobeTable;
vec3 lafortuneTabulated(vec3 u, vec3 v, vec3 n) {
  float cosine = dot(u, v), mirror = 2.0 * dot(u, n) * dot(v, n) - cosine;
  return exp2(texture(uLobeTable, vec2(cosine, mirror) * uLobeTableScale + 0.5).rgb);
}
#endif
)";

inline constexpr const char* kVertex = R"(
layout(location = 0) in vec3 aPosition;
layout(location = 1) in vec3 aNormal;
layout(location = 2) in vec2 aUv;
layout(location = 3) in vec3 aDU;
layout(location = 4) in vec3 aDV;
layout(location = 5) in vec3 aNuv;
uniform mat4 uViewProj;
uniform mat4 uModel;
uniform vec3 uCameraObj;      // camera position in object space
uniform vec4 uLightObj[LIGHT_COUNT];  // object space: xyz position (w = 1) or direction (w = 0)
uniform vec3 uLightE[LIGHT_COUNT];    // colour x intensity
out vec2 vUv;
out vec3 vPosition;  // object space: light and view directions are formed per pixel
#ifdef SPECULAR_VERTEX
out vec3 vSpecular;
#endif
#ifdef FINE_STRUCTURE
out vec3 vT;
#ifdef BASIS_MIKKTSPACE
out float vSign;
#else
out vec3 vB;
#endif
#endif
out vec3 vN;
void main() {
  // The frame the map's normal is taken through (interpolated, unnormalised).
  vN = aNuv;
#ifdef FINE_STRUCTURE
  vT = aDU;
#ifdef BASIS_MIKKTSPACE
  // aDU = T, aNuv = N, aDV = the vertex's bitangent sign * cross(N, T).
  vSign = dot(aDV, cross(aNuv, aDU)) < 0.0 ? -1.0 : 1.0;
#else
  vB = aDV;
#endif
#endif
  vPosition = aPosition;
#ifdef SPECULAR_VERTEX
  vec3 V = normalize(uCameraObj - aPosition);
  vec3 n = normalize(aNormal);
  vSpecular = vec3(0.0);
  for (int i = 0; i < LIGHT_COUNT; ++i) {
    vec3 L = uLightObj[i].w > 0.5 ? normalize(uLightObj[i].xyz - aPosition) : normalize(uLightObj[i].xyz);
    vSpecular += lafortune(L, V, n) * uLightE[i] * max(dot(n, L), 0.0);
  }
#endif
  vUv = aUv;
  gl_Position = uViewProj * uModel * vec4(aPosition, 1.0);
}
)";

inline constexpr const char* kFragment = R"(
in vec2 vUv;
in vec3 vPosition;
uniform vec3 uCameraObj;
uniform vec4 uLightObj[LIGHT_COUNT];
#ifdef SPECULAR_VERTEX
in vec3 vSpecular;
#endif
#ifdef FINE_STRUCTURE
in vec3 vT;
#ifdef BASIS_MIKKTSPACE
in float vSign;
#else
in vec3 vB;
#endif
#endif
in vec3 vN;
uniform sampler2D uNormalMap;
uniform sampler2D uAlbedo;
uniform vec2 uNormalRepeat, uAlbedoRepeat;
uniform vec3 uLightE[LIGHT_COUNT];
uniform float uDiffuseScale;
uniform float uExposure;
out vec4 fragColor;
#ifdef SCATTERING
// Pre-integrated skin scattering (SkinScattering.h): the lights' diffuse
// over N.L (x) and the mesh's curvature (y, per millimetre).
uniform sampler2D uScattering;
uniform vec2 uScatteringCoord;  // N.L to the table's x: scale, offset
uniform vec2 uCurvatureScale;   // curvature per mesh unit to the table's y: scale, offset
uniform float uSoftenLevels;    // SOFTEN_DIFFUSE: the diffuse's normal map this many mip levels coarser
#endif
// The albedo texture holds sRGB-encoded RGBA8 (PreviewRenderer::setAlbedo):
// decoded with a degree-4 fit of the power segment (within 0.3 % of the
// exact decode on every 8-bit value; exact at 0 and 1) and the linear toe.
vec3 albedoLinear(vec3 e) {
  vec3 p = 0.000955284 + e * (0.031196612 + e * (0.540962955 + e * (0.571737426 + e * -0.144852278)));
  return mix(e / 12.92, p, step(vec3(0.04045), e));
}
void main() {
#ifdef FINE_STRUCTURE
  vec4 texel = texture(uNormalMap, vUv * uNormalRepeat);
  vec3 t = texel.xyz * 2.0 - 1.0;
  // Where the map is minified, the diffuse sees the mean of the normals the
  // texel covers: shorter than one (|N| = 1 / (1 + s2)) for the environment
  // and the scattered light, the spread table for the lights.
  float diffuseLength = 1.0;
#ifdef TOKSVIG
  gNormalSpread = texel.a;
  gNormalVariance = NORMAL_VARIANCE_KNEE * (exp2(gNormalSpread * NORMAL_VARIANCE_LOG2_RANGE) - 1.0);
  diffuseLength = 1.0 / (1.0 + gNormalVariance);
  // The alpha holds the spread inside each texel; the filter's blend of
  // texels (trilinear, and the anisotropic taps along the footprint) adds
  // the spread between them, which shortens the blended mean further
  // (Toksvig's own measure: |t| against the 1 / (1 + s2) the alpha gives).
  // Counted where the pixel covers more than a texel (blending a magnified
  // map interpolates, it does not average), past the most an 8-bit texel's
  // rounding can shorten it (sqrt(3) / 255 of a length about 0.9).
  vec2 texels = vUv * uNormalRepeat * vec2(textureSize(uNormalMap, 0));
  vec2 dx = dFdx(texels), dy = dFdy(texels);
  float minified = clamp((max(dot(dx, dx), dot(dy, dy)) - 1.0) / 3.0, 0.0, 1.0);  // from 1 to 2 texels a pixel
  float between = minified * max(0.0, diffuseLength / max(length(t), 1e-3) - 1.0 - 0.008);
  if (between > 0.0) {
    gNormalVariance = min((1.0 + gNormalVariance) * (1.0 + between) - 1.0, 1.0);
    gNormalSpread = encodedVariance(gNormalVariance);
    diffuseLength = 1.0 / (1.0 + gNormalVariance);
  }
#endif
#ifdef BASIS_MIKKTSPACE
  vec3 B = vSign * cross(vN, vT);
#else
  vec3 B = vB;
#endif
  vec3 N = normalize(t.x * vT + t.y * B + t.z * vN);
#else
  vec3 N = normalize(vN);
  float diffuseLength = 1.0;
#endif
  vec3 V = normalize(uCameraObj - vPosition);
#ifdef TOKSVIG
  setMirrorSpread(dot(N, V));
#endif
  vec3 albedo = albedoLinear(texture(uAlbedo, vUv * uAlbedoRepeat).rgb);
  vec3 c = vec3(0.0);
#ifdef SCATTERING
  // The mesh's curvature where this pixel lies: how far the interpolated
  // normal turns per unit of surface between neighbouring pixels (Penner).
  vec3 Ng = normalize(vN);
  float curvature = length(fwidth(Ng)) / max(length(fwidth(vPosition)), 1e-20);
  float scatterY = curvature * uCurvatureScale.x + uCurvatureScale.y;
#ifdef SOFTEN_DIFFUSE
  vec3 td = texture(uNormalMap, vUv * uNormalRepeat, uSoftenLevels).xyz * 2.0 - 1.0;
  vec3 Nd = normalize(td.x * vT + td.y * B + td.z * vN);
#else
  vec3 Nd = N;
#endif
#endif
  for (int i = 0; i < LIGHT_COUNT; ++i) {
    vec3 L = normalize(uLightObj[i].xyz - vPosition * uLightObj[i].w);
    float ndl = dot(N, L);
#ifdef SCATTERING
    // Scattered light reaches past the terminator: the diffuse is read down to N.L = -1.
    c += albedo * (uDiffuseScale / 3.14159265 * diffuseLength) * uLightE[i] *
         texture(uScattering, vec2(dot(Nd, L) * uScatteringCoord.x + uScatteringCoord.y, scatterY)).rgb;
#ifdef SPECULAR_PIXEL
#ifdef TOKSVIG
    float cosine = spreadCosine(ndl);
    if (cosine > 0.0) c += prefilteredLobes(L, V, N, cosine) * uLightE[i];
#else
    if (ndl > 0.0) c += lafortuneTabulated(L, V, N) * uLightE[i] * ndl;
#endif
#endif
#elif defined(TOKSVIG)
    float cosine = spreadCosine(ndl);
    c += albedo * (uDiffuseScale / 3.14159265) * uLightE[i] * cosine;
#ifdef SPECULAR_PIXEL
    if (cosine > 0.0) c += prefilteredLobes(L, V, N, cosine) * uLightE[i];
#endif
#else
    // Unlit texels skip the lobes (llvmpipe skips a branch no pixel of a block takes).
    if (ndl > 0.0) {
      c += albedo * (uDiffuseScale / 3.14159265) * uLightE[i] * ndl;
#ifdef SPECULAR_PIXEL
      c += lafortuneTabulated(L, V, N) * uLightE[i] * ndl;
#endif
    }
#endif
  }
#ifdef SPECULAR_VERTEX
  c += vSpecular;
#endif
#ifdef ENVIRONMENT
#ifdef SPECULAR_VERTEX
  vec3 specularNormal = normalize(vN);
#else
  vec3 specularNormal = N;
#endif
  // The spread's band-2 attenuation, 1 - 3 |N| / k, where 1 / k = s2 / (1 + s2) = 1 - |N| (NormalVariance.h).
  float band2 = 1.0 - 3.0 * diffuseLength * (1.0 - diffuseLength);
  c += uEnvIntensity * (albedo * (uDiffuseScale / 3.14159265) * environmentDiffuse(N, diffuseLength, band2) + environmentSpecular(specularNormal, V));
#endif
  c *= uExposure;
  fragColor = outputColour(c);
}
)";

}  // namespace skg::shaders
