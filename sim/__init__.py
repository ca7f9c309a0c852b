"""The PyBullet world: youBot model, arena, objects, controllers, sensors and fault injection."""
