# mqa object catalogue (data, validated by components/common/catalogue/catalogue.cc).
#
# Units: metres, kilograms, degrees. Colours are linear RGB in [0, 1].
# Each category:
#   name          unique, lower case
#   size_range    [min, max] uniform scale factor drawn per instance, applied to every shape
#   mass_kg       [min, max] drawn per instance (physics floors it, see contact_proxy.h)
#   palette       body colours, one drawn per instance        (shapes with color: body)
#   accent_palette optional accent colours, one drawn per instance (color: accent)
#   rest_rpy_deg  optional list of resting orientations [roll, pitch, yaw] of the object frame;
#                 the generator draws one, adds a random yaw and up to tilt_deg of tilt.
#                 Default [[0, 0, 0], [180, 0, 0]] (face up or face down).
#   tilt_deg      optional, default 10
#   shapes        list of primitives in the object frame (re-centred on the collision bounding
#                 box at load). Each shape:
#     kind        box | cylinder | sphere
#     half_extents [x, y, z]              (box)
#     radius, half_length                 (cylinder, axis along the shape's z)
#     radius                              (sphere)
#     pos         optional [x, y, z], rpy_deg optional [roll, pitch, yaw]
#     color       body | accent | [r, g, b]
#     visual_only optional bool (printed detail: drawn, ignored by physics)
#     repeat      optional {count: [nx, ny], step: [dx, dy]}: a grid of copies centred on pos
categories:
  - name: book
    size_range: [0.85, 1.15]
    mass_kg: [0.35, 0.6]
    palette: [[0.55, 0.08, 0.08], [0.08, 0.2, 0.5], [0.1, 0.4, 0.15], [0.6, 0.45, 0.1], [0.3, 0.1, 0.35]]
    accent_palette: [[0.9, 0.85, 0.6], [0.95, 0.95, 0.95], [0.1, 0.1, 0.1]]
    shapes:
      - {kind: box, half_extents: [0.10, 0.075, 0.015], color: body}
      - {kind: box, half_extents: [0.0985, 0.0735, 0.0138], pos: [0.0025, 0, 0], color: [0.92, 0.9, 0.8], visual_only: true}
      - {kind: box, half_extents: [0.006, 0.0752, 0.0152], pos: [-0.095, 0, 0], color: accent, visual_only: true}
      - {kind: box, half_extents: [0.055, 0.012, 0.0003], pos: [0.01, 0.03, 0.0152], color: accent, visual_only: true}
      # underside (back cover): a blurb block and a white barcode label
      - {kind: box, half_extents: [0.05, 0.025, 0.0003], pos: [0.01, 0.02, -0.0152], color: accent, visual_only: true}
      - {kind: box, half_extents: [0.022, 0.014, 0.0003], pos: [0.06, -0.045, -0.0152], color: [0.97, 0.97, 0.97], visual_only: true}
      - {kind: box, half_extents: [0.0012, 0.009, 0.0002], pos: [0.06, -0.045, -0.0156], color: [0.05, 0.05, 0.05], visual_only: true, repeat: {count: [6, 1], step: [0.006, 0]}}
  - name: notebook
    size_range: [0.85, 1.1]
    mass_kg: [0.12, 0.25]
    palette: [[0.9, 0.75, 0.1], [0.2, 0.6, 0.8], [0.85, 0.3, 0.5], [0.95, 0.95, 0.92]]
    accent_palette: [[0.15, 0.15, 0.15], [0.7, 0.7, 0.72]]
    shapes:
      - {kind: box, half_extents: [0.105, 0.074, 0.006], color: body}
      - {kind: sphere, radius: 0.004, pos: [-0.1, 0, 0.0045], color: accent, visual_only: true, repeat: {count: [1, 9], step: [0, 0.016]}}
      - {kind: box, half_extents: [0.035, 0.015, 0.0003], pos: [0.03, 0.03, 0.0061], color: [0.97, 0.97, 0.97], visual_only: true}
      # underside (back cover): the spiral from behind, a dark band along one edge, a barcode label
      - {kind: sphere, radius: 0.004, pos: [-0.1, 0, -0.0045], color: accent, visual_only: true, repeat: {count: [1, 9], step: [0, 0.016]}}
      - {kind: box, half_extents: [0.105, 0.012, 0.0003], pos: [0, -0.058, -0.0061], color: [0.12, 0.12, 0.13], visual_only: true}
      - {kind: box, half_extents: [0.018, 0.012, 0.0003], pos: [0.07, 0.045, -0.0061], color: [0.97, 0.97, 0.97], visual_only: true}
  - name: keyboard
    size_range: [0.72, 0.8]
    mass_kg: [0.45, 0.7]
    palette: [[0.12, 0.12, 0.13], [0.85, 0.85, 0.86], [0.35, 0.35, 0.38]]
    accent_palette: [[0.6, 0.6, 0.62], [0.2, 0.2, 0.22], [0.95, 0.95, 0.95]]
    shapes:
      - {kind: box, half_extents: [0.21, 0.07, 0.012], color: body}
      - {kind: box, half_extents: [0.0125, 0.0105, 0.003], pos: [-0.025, 0.018, 0.013], color: accent, visual_only: true, repeat: {count: [14, 4], step: [0.0285, 0.024]}}
      - {kind: box, half_extents: [0.075, 0.0105, 0.003], pos: [-0.03, -0.05, 0.013], color: accent, visual_only: true}
      - {kind: box, half_extents: [0.02, 0.045, 0.003], pos: [0.175, 0.0, 0.013], color: accent, visual_only: true}
      # underside: two black rubber strips along the front edge, two grey fold-out feet along the
      # back edge, a white label with a barcode
      - {kind: box, half_extents: [0.07, 0.006, 0.0015], pos: [0, -0.056, -0.0125], color: [0.04, 0.04, 0.04], visual_only: true, repeat: {count: [2, 1], step: [0.2, 0]}}
      - {kind: box, half_extents: [0.022, 0.007, 0.002], pos: [0, 0.058, -0.0125], color: [0.5, 0.5, 0.52], visual_only: true, repeat: {count: [2, 1], step: [0.3, 0]}}
      - {kind: box, half_extents: [0.035, 0.02, 0.0003], pos: [0, -0.01, -0.0122], color: [0.96, 0.96, 0.96], visual_only: true}
      - {kind: box, half_extents: [0.0015, 0.012, 0.0002], pos: [0.01, -0.01, -0.0126], color: [0.04, 0.04, 0.04], visual_only: true, repeat: {count: [6, 1], step: [0.008, 0]}}
  - name: calculator
    size_range: [0.9, 1.1]
    mass_kg: [0.1, 0.2]
    palette: [[0.15, 0.15, 0.17], [0.55, 0.55, 0.6], [0.1, 0.2, 0.35]]
    accent_palette: [[0.9, 0.9, 0.9], [0.95, 0.5, 0.1]]
    shapes:
      - {kind: box, half_extents: [0.04, 0.08, 0.008], color: body}
      - {kind: box, half_extents: [0.032, 0.015, 0.0005], pos: [0, 0.052, 0.0082], color: [0.55, 0.62, 0.5], visual_only: true}
      - {kind: box, half_extents: [0.0065, 0.0055, 0.0012], pos: [0, -0.018, 0.0085], color: accent, visual_only: true, repeat: {count: [4, 6], step: [0.018, 0.016]}}
      # underside: a grey battery cover with a screw, four rubber feet, a white label
      - {kind: box, half_extents: [0.03, 0.024, 0.0004], pos: [0, -0.042, -0.0082], color: [0.45, 0.45, 0.47], visual_only: true}
      - {kind: cylinder, radius: 0.0025, half_length: 0.0004, pos: [0, -0.024, -0.0087], color: [0.8, 0.8, 0.82], visual_only: true}
      - {kind: cylinder, radius: 0.0045, half_length: 0.001, pos: [0, 0, -0.0085], color: [0.04, 0.04, 0.04], visual_only: true, repeat: {count: [2, 2], step: [0.062, 0.142]}}
      - {kind: box, half_extents: [0.018, 0.012, 0.0003], pos: [0, 0.035, -0.0082], color: [0.96, 0.96, 0.96], visual_only: true}
  - name: phone
    size_range: [0.9, 1.1]
    mass_kg: [0.14, 0.22]
    palette: [[0.05, 0.05, 0.06], [0.85, 0.85, 0.87], [0.5, 0.15, 0.2], [0.2, 0.3, 0.45]]
    accent_palette: [[0.05, 0.1, 0.25], [0.1, 0.2, 0.35]]
    shapes:
      - {kind: box, half_extents: [0.037, 0.075, 0.004], color: body}
      - {kind: box, half_extents: [0.034, 0.068, 0.0003], pos: [0, 0, 0.0041], color: accent, visual_only: true}
      # underside: a dark camera module with two lenses in light metal rings, a light logo
      - {kind: box, half_extents: [0.012, 0.017, 0.0006], pos: [0.018, 0.05, -0.0043], color: [0.04, 0.04, 0.045], visual_only: true}
      - {kind: cylinder, radius: 0.0065, half_length: 0.0006, pos: [0.018, 0.042, -0.0047], color: [0.7, 0.7, 0.72], visual_only: true, repeat: {count: [1, 2], step: [0, 0.016]}}
      - {kind: cylinder, radius: 0.0045, half_length: 0.0006, pos: [0.018, 0.042, -0.0051], color: [0.02, 0.02, 0.03], visual_only: true, repeat: {count: [1, 2], step: [0, 0.016]}}
      - {kind: cylinder, radius: 0.011, half_length: 0.0003, pos: [0, -0.01, -0.0042], color: [0.82, 0.82, 0.84], visual_only: true}
  - name: mouse
    size_range: [0.9, 1.1]
    mass_kg: [0.08, 0.12]
    palette: [[0.1, 0.1, 0.1], [0.9, 0.9, 0.9], [0.3, 0.3, 0.35], [0.6, 0.1, 0.1]]
    accent_palette: [[0.4, 0.4, 0.4], [0.05, 0.05, 0.05]]
    rest_rpy_deg: [[0, 0, 0]]
    shapes:
      - {kind: box, half_extents: [0.03, 0.05, 0.014], color: body}
      - {kind: box, half_extents: [0.025, 0.035, 0.004], pos: [0, -0.005, 0.016], color: body, visual_only: true}
      - {kind: cylinder, radius: 0.005, half_length: 0.002, pos: [0, 0.033, 0.016], rpy_deg: [0, 90, 0], color: accent, visual_only: true}
      - {kind: box, half_extents: [0.0006, 0.02, 0.0005], pos: [0, 0.028, 0.0201], color: accent, visual_only: true}
  - name: pen
    size_range: [0.85, 1.1]
    mass_kg: [0.01, 0.02]
    palette: [[0.1, 0.2, 0.7], [0.7, 0.1, 0.1], [0.1, 0.1, 0.1], [0.1, 0.55, 0.2], [0.9, 0.9, 0.9]]
    accent_palette: [[0.1, 0.1, 0.1], [0.75, 0.75, 0.78]]
    rest_rpy_deg: [[0, 0, 0]]
    tilt_deg: 5
    shapes:
      - {kind: cylinder, radius: 0.005, half_length: 0.07, rpy_deg: [0, 90, 0], color: body}
      - {kind: cylinder, radius: 0.0058, half_length: 0.025, pos: [0.05, 0, 0], rpy_deg: [0, 90, 0], color: accent, visual_only: true}
      - {kind: box, half_extents: [0.015, 0.0012, 0.001], pos: [0.045, 0, 0.0062], color: accent, visual_only: true}
  - name: screwdriver
    size_range: [0.85, 1.15]
    mass_kg: [0.05, 0.1]
    palette: [[0.85, 0.2, 0.05], [0.95, 0.75, 0.05], [0.1, 0.3, 0.7], [0.1, 0.5, 0.2]]
    accent_palette: [[0.1, 0.1, 0.1]]
    rest_rpy_deg: [[0, 0, 0]]
    tilt_deg: 5
    shapes:
      - {kind: cylinder, radius: 0.013, half_length: 0.05, pos: [-0.045, 0, 0], rpy_deg: [0, 90, 0], color: body}
      - {kind: cylinder, radius: 0.0035, half_length: 0.05, pos: [0.055, 0, 0], rpy_deg: [0, 90, 0], color: [0.75, 0.75, 0.78]}
      - {kind: box, half_extents: [0.04, 0.0025, 0.0006], pos: [-0.045, 0, 0.0131], color: accent, visual_only: true}
  - name: key
    size_range: [0.85, 1.15]
    mass_kg: [0.006, 0.015]
    palette: [[0.78, 0.76, 0.7], [0.8, 0.65, 0.3], [0.6, 0.6, 0.62]]
    accent_palette: [[0.1, 0.1, 0.12], [0.2, 0.3, 0.7], [0.7, 0.15, 0.15]]
    tilt_deg: 3
    shapes:
      - {kind: cylinder, radius: 0.013, half_length: 0.0015, pos: [-0.018, 0, 0], color: body}
      - {kind: box, half_extents: [0.019, 0.0045, 0.0012], pos: [0.012, 0, 0], color: body}
      - {kind: box, half_extents: [0.003, 0.002, 0.0012], pos: [0.024, -0.005, 0], color: body, visual_only: true, repeat: {count: [2, 1], step: [0.008, 0]}}
      - {kind: cylinder, radius: 0.0035, half_length: 0.0016, pos: [-0.024, 0, 0], color: [0.05, 0.05, 0.05], visual_only: true}
      - {kind: cylinder, radius: 0.0135, half_length: 0.0008, pos: [-0.018, 0, 0.0009], color: accent, visual_only: true}
      - {kind: cylinder, radius: 0.0135, half_length: 0.0008, pos: [-0.018, 0, -0.0009], color: accent, visual_only: true}
  - name: scissors
    size_range: [0.85, 1.15]
    mass_kg: [0.04, 0.08]
    palette: [[0.75, 0.75, 0.78], [0.7, 0.7, 0.7]]
    accent_palette: [[0.1, 0.3, 0.8], [0.85, 0.15, 0.1], [0.1, 0.1, 0.1], [0.95, 0.55, 0.05]]
    tilt_deg: 3
    shapes:
      - {kind: box, half_extents: [0.045, 0.005, 0.002], pos: [0.035, 0.003, 0], rpy_deg: [0, 0, -5], color: body}
      - {kind: box, half_extents: [0.045, 0.005, 0.002], pos: [0.035, -0.003, 0], rpy_deg: [0, 0, 5], color: body, visual_only: true}
      - {kind: cylinder, radius: 0.014, half_length: 0.003, pos: [-0.03, 0.014, 0], color: accent}
      - {kind: cylinder, radius: 0.014, half_length: 0.003, pos: [-0.03, -0.014, 0], color: accent}
      - {kind: cylinder, radius: 0.008, half_length: 0.0031, pos: [-0.03, 0.014, 0], color: [0.05, 0.05, 0.05], visual_only: true}
      - {kind: cylinder, radius: 0.008, half_length: 0.0031, pos: [-0.03, -0.014, 0], color: [0.05, 0.05, 0.05], visual_only: true}
      - {kind: cylinder, radius: 0.003, half_length: 0.0025, pos: [-0.005, 0, 0], color: [0.3, 0.3, 0.3], visual_only: true}
  - name: clock
    size_range: [0.8, 1.1]
    mass_kg: [0.25, 0.45]
    palette: [[0.1, 0.1, 0.1], [0.75, 0.1, 0.1], [0.85, 0.85, 0.85], [0.1, 0.3, 0.6]]
    shapes:
      - {kind: cylinder, radius: 0.08, half_length: 0.02, color: body}
      - {kind: cylinder, radius: 0.071, half_length: 0.0005, pos: [0, 0, 0.0203], color: [0.97, 0.96, 0.92], visual_only: true}
      - {kind: box, half_extents: [0.022, 0.0025, 0.0005], pos: [0.018, 0, 0.0212], rpy_deg: [0, 0, 30], color: [0.05, 0.05, 0.05], visual_only: true}
      - {kind: box, half_extents: [0.0015, 0.03, 0.0005], pos: [-0.005, 0.025, 0.0214], rpy_deg: [0, 0, 10], color: [0.05, 0.05, 0.05], visual_only: true}
      - {kind: cylinder, radius: 0.004, half_length: 0.0008, pos: [0, 0, 0.0216], color: [0.7, 0.1, 0.1], visual_only: true}
      - {kind: box, half_extents: [0.0015, 0.006, 0.0004], pos: [0, 0.062, 0.0209], color: [0.05, 0.05, 0.05], visual_only: true, repeat: {count: [1, 2], step: [0, -0.124]}}
      - {kind: box, half_extents: [0.006, 0.0015, 0.0004], pos: [0.062, 0, 0.0209], color: [0.05, 0.05, 0.05], visual_only: true, repeat: {count: [2, 1], step: [-0.124, 0]}}
      # underside (back): a grey battery compartment, a white setting knob, a hanging slot
      - {kind: box, half_extents: [0.026, 0.018, 0.0006], pos: [0, -0.02, -0.0203], color: [0.35, 0.35, 0.37], visual_only: true}
      - {kind: cylinder, radius: 0.009, half_length: 0.001, pos: [0, 0.022, -0.0205], color: [0.92, 0.92, 0.9], visual_only: true}
      - {kind: box, half_extents: [0.008, 0.003, 0.0004], pos: [0, 0.06, -0.0203], color: [0.05, 0.05, 0.05], visual_only: true}
  - name: cup
    size_range: [0.85, 1.1]
    mass_kg: [0.15, 0.3]
    palette: [[0.95, 0.95, 0.95], [0.8, 0.2, 0.15], [0.2, 0.45, 0.75], [0.95, 0.8, 0.2]]
    rest_rpy_deg: [[0, 0, 0], [90, 0, 0]]
    shapes:
      - {kind: cylinder, radius: 0.04, half_length: 0.048, color: body}
      - {kind: cylinder, radius: 0.035, half_length: 0.0005, pos: [0, 0, 0.0483], color: [0.25, 0.15, 0.08], visual_only: true}
      - {kind: box, half_extents: [0.012, 0.005, 0.028], pos: [0.049, 0, 0], color: body}
  - name: bottle
    size_range: [0.85, 1.1]
    mass_kg: [0.15, 0.35]
    palette: [[0.6, 0.8, 0.9], [0.2, 0.6, 0.25], [0.85, 0.85, 0.9], [0.45, 0.25, 0.1]]
    accent_palette: [[0.9, 0.1, 0.1], [0.1, 0.2, 0.8], [0.95, 0.95, 0.95]]
    rest_rpy_deg: [[0, 0, 0]]
    tilt_deg: 4
    shapes:
      - {kind: cylinder, radius: 0.033, half_length: 0.08, rpy_deg: [0, 90, 0], color: body}
      - {kind: cylinder, radius: 0.013, half_length: 0.025, pos: [0.1, 0, 0], rpy_deg: [0, 90, 0], color: body}
      - {kind: cylinder, radius: 0.015, half_length: 0.008, pos: [0.128, 0, 0], rpy_deg: [0, 90, 0], color: accent}
      - {kind: cylinder, radius: 0.0335, half_length: 0.035, pos: [-0.01, 0, 0], rpy_deg: [0, 90, 0], color: accent, visual_only: true}
  - name: can
    size_range: [0.9, 1.1]
    mass_kg: [0.2, 0.36]
    palette: [[0.85, 0.05, 0.05], [0.1, 0.3, 0.75], [0.1, 0.6, 0.2], [0.95, 0.8, 0.1], [0.15, 0.15, 0.15]]
    rest_rpy_deg: [[0, 0, 0], [90, 0, 0]]
    shapes:
      - {kind: cylinder, radius: 0.033, half_length: 0.06, color: body}
      - {kind: cylinder, radius: 0.029, half_length: 0.0005, pos: [0, 0, 0.0602], color: [0.78, 0.78, 0.8], visual_only: true}
      - {kind: cylinder, radius: 0.029, half_length: 0.0005, pos: [0, 0, -0.0602], color: [0.78, 0.78, 0.8], visual_only: true}
      - {kind: box, half_extents: [0.008, 0.004, 0.0004], pos: [0.012, 0, 0.0607], color: [0.6, 0.6, 0.62], visual_only: true}
  - name: eraser
    size_range: [0.8, 1.2]
    mass_kg: [0.015, 0.03]
    palette: [[0.95, 0.6, 0.7], [0.95, 0.95, 0.95], [0.3, 0.5, 0.9]]
    accent_palette: [[0.1, 0.3, 0.8], [0.1, 0.1, 0.1], [0.9, 0.7, 0.1]]
    shapes:
      - {kind: box, half_extents: [0.03, 0.012, 0.007], color: body}
      - {kind: box, half_extents: [0.017, 0.0123, 0.0073], pos: [0.01, 0, 0], color: accent, visual_only: true}
  - name: wallet
    size_range: [0.9, 1.1]
    mass_kg: [0.1, 0.2]
    palette: [[0.35, 0.2, 0.1], [0.1, 0.1, 0.1], [0.5, 0.3, 0.15], [0.55, 0.1, 0.15]]
    accent_palette: [[0.75, 0.65, 0.4], [0.6, 0.6, 0.6]]
    shapes:
      - {kind: box, half_extents: [0.055, 0.045, 0.009], color: body}
      - {kind: box, half_extents: [0.055, 0.0012, 0.0003], pos: [0, 0.02, 0.0091], color: accent, visual_only: true}
      - {kind: box, half_extents: [0.0525, 0.0425, 0.0002], pos: [0, 0, 0.0091], color: body, visual_only: true}
      - {kind: cylinder, radius: 0.004, half_length: 0.0008, pos: [0.045, 0.02, 0.0095], color: accent, visual_only: true}
