"""World model (scenarios, floor plan, generated worlds), simulation backends and vision."""
