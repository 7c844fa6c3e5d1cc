# The five food items of thesis ch. 8 (Fig. 8.6). Sizes and masses are typical of the
# real items as served; masses follow from the volume and the density of the food
# (cooked meat and vegetables about 1.0 g/cm^3, shortbread about 0.8 g/cm^3).
# Friction and compliance are estimates: moist cooked food on PLA/ABS-like resin grips
# moderately (mu 0.4-0.8); zucchini sticks (thesis ch. 8.4), cookies are stiff (ch. 8.4).
# Colours are the items' real colours, for the vision pipeline.
# A new item is added here alone: shape, size, mass, friction, compliance, colour.
items:
  meatball:
    shape: sphere
    radius_m: 0.015            # 3 cm meatball: 14 cm^3 x 1.05 g/cm^3 = 15 g
    mass_kg: 0.015
    lateral_friction: 0.6
    rolling_friction: 0.003        # soft, not quite round: rolls far less than a ball
    spinning_friction: 0.0005
    compliance: {contact_stiffness_n_m: 3000.0, contact_damping_n_s_m: 20.0, damage_force_n: 15.0}
    colour_rgb: [110, 60, 35]
    source: "3 cm cocktail meatball; density of cooked minced meat ~1.05 g/cm^3"
  cookie:
    shape: disc
    radius_m: 0.025            # 5 cm x 1 cm shortbread: 19.6 cm^3 x 0.75 g/cm^3 = 15 g
    thickness_m: 0.010
    edge_radius_m: 0.003
    mass_kg: 0.015
    lateral_friction: 0.5
    rolling_friction: 0.0005
    spinning_friction: 0.0005
    compliance: {contact_stiffness_n_m: 20000.0, contact_damping_n_s_m: 50.0, damage_force_n: 20.0}
    colour_rgb: [205, 160, 90]
    source: "5 cm round butter cookie, about 15 g"
  carrot:
    shape: cylinder
    radius_m: 0.009            # baby carrot 6 cm x 1.8 cm: 15 cm^3 x 1.03 g/cm^3 = 16 g
    length_m: 0.060
    mass_kg: 0.016
    lateral_friction: 0.5
    rolling_friction: 0.002        # tapered and soft: it rolls in a short arc, not far
    spinning_friction: 0.0005
    compliance: {contact_stiffness_n_m: 15000.0, contact_damping_n_s_m: 40.0, damage_force_n: 30.0}
    colour_rgb: [235, 120, 30]
    source: "baby carrot, 5-7 cm long, 1.5-2 cm thick, ~15 g"
  sausage:
    shape: cylinder
    radius_m: 0.010            # cocktail sausage 7 cm x 2 cm: 22 cm^3 x 1.0 g/cm^3 = 22 g
    length_m: 0.070
    mass_kg: 0.022
    lateral_friction: 0.45
    rolling_friction: 0.002        # soft skin, slightly bent: rolls less than a rigid rod
    spinning_friction: 0.0005
    compliance: {contact_stiffness_n_m: 5000.0, contact_damping_n_s_m: 25.0, damage_force_n: 12.0}
    colour_rgb: [190, 90, 70]
    source: "Vienna/cocktail sausage, 6-8 cm, ~20 g"
  zucchini:
    shape: disc
    radius_m: 0.018            # 3.6 cm x 0.8 cm slice: 8.1 cm^3 x 0.95 g/cm^3 = 8 g
    thickness_m: 0.008
    edge_radius_m: 0.002
    mass_kg: 0.008
    lateral_friction: 0.9
    rolling_friction: 0.0005
    spinning_friction: 0.0005
    compliance: {contact_stiffness_n_m: 8000.0, contact_damping_n_s_m: 30.0, damage_force_n: 10.0}
    colour_rgb: [120, 170, 60]
    source: "zucchini slice; its moist surface sticks (thesis ch. 8.4), hence the high friction"
