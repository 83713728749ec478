# Shading code of both back ends, header-only and PN_HOST_DEVICE where kernels
# use it: raytrace/ and cuda/ include it as it is.
penumbra_library(shading HEADER_ONLY
  PUBLIC_DEPS penumbra::engine)
