// scenes/cornell-glass.json for POV-Ray 3.7, for tools/povray/compare.sh.
// Same geometry, camera, trace depth and area-light samples; the radiometry
// is only approximately matched (POV-Ray lights have no physical units), so
// the comparison is of time at equal work, not of pixel values.
// `right -x` makes POV-Ray's left-handed camera see the scene as Penumbra's
// right-handed one does.
#version 3.7;
global_settings { assumed_gamma 1.0 max_trace_level 9 ambient_light 0 }

camera {
  perspective
  location <278, 273, -800>
  look_at <278, 273, 0>
  up y
  right -x
  angle 39.3
}

#declare White = texture { pigment { rgb <0.73, 0.73, 0.73> } finish { ambient 0 diffuse 1 } }
#declare Red = texture { pigment { rgb <0.63, 0.065, 0.05> } finish { ambient 0 diffuse 1 } }
#declare Green = texture { pigment { rgb <0.14, 0.45, 0.091> } finish { ambient 0 diffuse 1 } }

// The lamp: a 130 x 105 area light, 2 x 2 jittered shadow rays per point
// (Penumbra's light_samples 4), and its visible quad.
light_source {
  <278, 548.7, 279.5>
  color rgb <17, 12, 4> * 0.9
  area_light <130, 0, 0>, <0, 0, 105>, 2, 2
  jitter
  fade_distance 300 fade_power 2
  looks_like {
    polygon { 5, <-65, 0, -52.5>, <65, 0, -52.5>, <65, 0, 52.5>, <-65, 0, 52.5>, <-65, 0, -52.5>
      texture { pigment { rgb <17, 12, 4> } finish { emission 1 diffuse 0 } } no_shadow }
  }
}

polygon { 5, <552.8, 0, 0>, <0, 0, 0>, <0, 0, 559.2>, <549.6, 0, 559.2>, <552.8, 0, 0> texture { White } }
polygon { 5, <556, 548.8, 0>, <556, 548.8, 559.2>, <0, 548.8, 559.2>, <0, 548.8, 0>, <556, 548.8, 0> texture { White } }
polygon { 5, <549.6, 0, 559.2>, <0, 0, 559.2>, <0, 548.8, 559.2>, <556, 548.8, 559.2>, <549.6, 0, 559.2> texture { White } }
polygon { 5, <0, 0, 559.2>, <0, 0, 0>, <0, 548.8, 0>, <0, 548.8, 559.2>, <0, 0, 559.2> texture { Green } }
polygon { 5, <552.8, 0, 0>, <549.6, 0, 559.2>, <556, 548.8, 559.2>, <556, 548.8, 0>, <552.8, 0, 0> texture { Red } }

sphere {
  <405, 100, 380>, 100
  texture { pigment { rgb 0 } finish { ambient 0 diffuse 0 reflection { 0.9 } } }
}

sphere {
  <180, 100, 200>, 100
  texture { pigment { rgbf <1, 1, 1, 1> } finish { ambient 0 diffuse 0 reflection { 0, 1 fresnel on } conserve_energy } }
  interior { ior 1.5 }
}
