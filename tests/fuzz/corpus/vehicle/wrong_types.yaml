name: x
body: {mass: .nan, inertia: [1e308, 1e308, 1e308]}
arms: {angles_deg: [0, 90], length: -1}
end_effector: {length: [1]}
