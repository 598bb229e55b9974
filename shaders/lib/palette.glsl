// The fill colour of a colour index: row (index mod u_palette_size) of the palette table, a
// texture 1024 texels wide (tables longer than 1024 colours continue on the next rows), so a
// colormap of thousands of colours costs one fetch, as eight do.
uniform sampler2D u_palette;
uniform int u_palette_size;

vec4 palette_color(float index) {
    int i = int(index + 0.5) % u_palette_size;
    return texelFetch(u_palette, ivec2(i & 1023, i >> 10), 0);
}
