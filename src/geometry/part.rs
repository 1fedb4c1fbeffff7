//! The robot's parts, the rigid bodies they ride on, and their materials.

/// A rigid body of the mechanism. Every body turns about the spin axis +z.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[repr(u32)]
pub enum Body {
    /// The support base with the magnet (static).
    Base = 0,
    /// Coil, dead coil, arms and ratchet ring: turns by θ_coil.
    CoilRotor = 1,
    /// The ratchet's inner shaft with its Kapton beams: turns by θ_shaft.
    Shaft = 2,
    /// The wing assembly (flywheel): turns by θ_wing.
    Wings = 3,
}

/// A surface material, looked up by the shader.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[repr(u32)]
pub enum Material {
    /// Aluminium sheet (wings, support base, hub, magnet holder).
    Aluminium = 0,
    /// Copper winding (coil, dead coil).
    Copper = 1,
    /// Ti6Al4V (titanium spring).
    Titanium = 2,
    /// Spring steel (steel spring).
    Steel = 3,
    /// Amber Kapton (ratchet beams, tubes).
    Kapton = 4,
    /// Nickel-plated NdFeB (magnet).
    NickelNdFeB = 5,
    /// Carbon fibre (rods, arms, ratchet ring).
    CarbonFibre = 6,
    /// Cured glue (the two grounded steel-spring beams, §II-F).
    Glue = 7,
}

impl Material {
    /// Number of materials.
    pub const COUNT: usize = 8;

    /// Every material, in index order.
    pub const ALL: [Material; Self::COUNT] = [
        Material::Aluminium,
        Material::Copper,
        Material::Titanium,
        Material::Steel,
        Material::Kapton,
        Material::NickelNdFeB,
        Material::CarbonFibre,
        Material::Glue,
    ];

    /// The material's name.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Material::Aluminium => "aluminium",
            Material::Copper => "copper",
            Material::Titanium => "titanium",
            Material::Steel => "spring steel",
            Material::Kapton => "Kapton",
            Material::NickelNdFeB => "nickel-plated NdFeB",
            Material::CarbonFibre => "carbon fibre",
            Material::Glue => "glue",
        }
    }
}

/// One part of Table III (some split further so each moves as one piece).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[repr(u32)]
pub enum Part {
    /// Hollow square support base (aluminium box).
    SupportBase = 0,
    /// Curved rod and post that hold the magnet inside the coil's path.
    MagnetHolder = 1,
    /// NdFeB magnet, Ø1.6 × 1.6 mm, in the coil bore.
    Magnet = 2,
    /// Carbon-fibre rod fixed in the base: the shaft's revolute joint.
    LowerRod = 3,
    /// Titanium torsion spring (8 beams) between base and coil rotor.
    TitaniumSpring = 4,
    /// The driven coil.
    Coil = 5,
    /// The balancing dead coil.
    DeadCoil = 6,
    /// The two rigid arms between the coils and the ring.
    Arms = 7,
    /// Ratchet ring with its zig-zag inner teeth.
    Ring = 8,
    /// Kapton tube in the shaft's lower face.
    LowerTube = 9,
    /// Ratchet inner shaft.
    Shaft = 10,
    /// The 10 elastic Kapton beams of the ratchet.
    KaptonBeams = 11,
    /// Kapton tube on the shaft's upper face.
    UpperTube = 12,
    /// Steel torsion spring (4 beams) between shaft and wings.
    SteelSpring = 13,
    /// Glue over the 2 grounded steel-spring beams.
    SteelGlue = 14,
    /// Carbon-fibre rod fixed in the wing hub.
    UpperRod = 15,
    /// Wing hub.
    WingHub = 16,
    /// The two aluminium wings.
    Wings = 17,
    /// The posts on the support base the arms meet at the coil's stop (§II-F).
    StopPosts = 18,
}

impl Part {
    /// Number of parts.
    pub const COUNT: usize = 19;

    /// Every part, in index order.
    pub const ALL: [Part; Self::COUNT] = [
        Part::SupportBase,
        Part::MagnetHolder,
        Part::Magnet,
        Part::LowerRod,
        Part::TitaniumSpring,
        Part::Coil,
        Part::DeadCoil,
        Part::Arms,
        Part::Ring,
        Part::LowerTube,
        Part::Shaft,
        Part::KaptonBeams,
        Part::UpperTube,
        Part::SteelSpring,
        Part::SteelGlue,
        Part::UpperRod,
        Part::WingHub,
        Part::Wings,
        Part::StopPosts,
    ];

    /// The bodies this part spans: (start, end). A part on one body has start = end; a spring is
    /// twisted from its start body (weight 0) to its end body (weight 1).
    #[must_use]
    pub fn bodies(self) -> (Body, Body) {
        use Body::*;
        match self {
            Part::SupportBase
            | Part::MagnetHolder
            | Part::Magnet
            | Part::LowerRod
            | Part::StopPosts => (Base, Base),
            Part::TitaniumSpring => (Base, CoilRotor),
            Part::Coil | Part::DeadCoil | Part::Arms | Part::Ring => (CoilRotor, CoilRotor),
            Part::LowerTube | Part::Shaft | Part::KaptonBeams | Part::UpperTube => (Shaft, Shaft),
            Part::SteelSpring | Part::SteelGlue => (Shaft, Wings),
            Part::UpperRod | Part::WingHub | Part::Wings => (Wings, Wings),
        }
    }

    /// The part's name; [`super::RobotMesh`] labels add its dimensions.
    #[must_use]
    pub fn label(self) -> &'static str {
        match self {
            Part::SupportBase => "support base (hollow Al box)",
            Part::MagnetHolder => "magnet holder",
            Part::Magnet => "NdFeB magnet",
            Part::LowerRod => "CF rod",
            Part::TitaniumSpring => "titanium spring",
            Part::Coil => "coil",
            Part::DeadCoil => "dead coil",
            Part::Arms => "arms",
            Part::Ring => "ratchet ring",
            Part::LowerTube => "Kapton tube",
            Part::Shaft => "inner shaft",
            Part::KaptonBeams => "Kapton beams",
            Part::UpperTube => "Kapton tube",
            Part::SteelSpring => "steel spring",
            Part::SteelGlue => "glued beams",
            Part::UpperRod => "CF rod",
            Part::WingHub => "wing hub",
            Part::Wings => "wings",
            Part::StopPosts => "coil stop posts",
        }
    }
}
