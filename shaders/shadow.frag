// Nothing to compute: the shadow mesh's own depth (the rasterizer's) is the caster's, close
// enough to the true surface (see the shadow mesh in renderer.cpp), and with no depth written
// or fragment discarded here, llvmpipe tests the depth before this runs.
void main() {}
