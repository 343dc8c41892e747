world: {arena: {width: 6, height: 6}}
