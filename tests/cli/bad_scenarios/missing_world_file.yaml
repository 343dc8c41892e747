world: worlds/no_such_world.yaml
