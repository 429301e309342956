"""Model data of warp-hand (hand, arm, objects, simulation parameters), installed as warp_hand.assets."""
