// Which pieces of a model are stems, leaves or static (model.h, rules 1-4). Names and extras
// are what a modeller says; geometry is the fallback and follows one idea: a stem is what holds
// things up. A piece that floats above the ground (a flower head) needs the grounded piece
// nearest to it as its stalk; pieces that all rise from the ground (a grass tuft) need no stem.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <string>
#include <vector>

#include "engine/model/model_internal.h"

namespace frond {

namespace {

// ---- names ----

// "leafsFall" -> {"leafs", "fall"}; "Stem.001" -> {"stem", "001"}.
std::vector<std::string> nameWords(const std::string& name) {
    std::vector<std::string> words;
    std::string word;
    for (size_t i = 0; i < name.size(); ++i) {
        unsigned char c = static_cast<unsigned char>(name[i]);
        bool hump = std::isupper(c) && i > 0 && std::islower(static_cast<unsigned char>(name[i - 1]));
        if (!std::isalnum(c) || hump) {
            if (!word.empty()) words.push_back(word);
            word.clear();
        }
        if (std::isalnum(c)) word += static_cast<char>(std::tolower(c));
    }
    if (!word.empty()) words.push_back(word);
    return words;
}

struct Keyword {
    const char* word;
    PartKind kind;
};
constexpr Keyword kKeywords[] = {
    {"stem", PartKind::Stem},    {"stalk", PartKind::Stem},  {"trunk", PartKind::Stem},
    {"branch", PartKind::Stem},  {"bark", PartKind::Stem},   {"wood", PartKind::Stem},
    {"twig", PartKind::Stem},    {"leaf", PartKind::Leaf},   {"leaves", PartKind::Leaf},
    {"blade", PartKind::Leaf},   {"frond", PartKind::Leaf},  {"petal", PartKind::Leaf},
    {"pot", PartKind::Static},   {"vase", PartKind::Static}, {"soil", PartKind::Static},
    {"ground", PartKind::Static}};

const Keyword* keywordOf(const std::string& word) {
    for (const Keyword& k : kKeywords) {
        std::string w = k.word;
        if (word == w || word == w + "s" || word == w + "es") return &k;
    }
    return nullptr;
}

// The kind a name states, when its words state exactly one ("stem_and_leaves" states none).
const Keyword* kindFromName(const std::string& name) {
    const Keyword* found = nullptr;
    for (const std::string& word : nameWords(name)) {
        const Keyword* k = keywordOf(word);
        if (!k) continue;
        if (found && found->kind != k->kind) return nullptr;
        if (!found) found = k;
    }
    return found;
}

// ---- shapes ----

// Eigenvectors of a symmetric 3x3 matrix by cyclic Jacobi rotations (Numerical Recipes 11.1);
// columns of the result, in no particular order.
glm::dmat3 symmetricEigenvectors(glm::dmat3 m) {
    glm::dmat3 v(1.0);
    for (int sweep = 0; sweep < 32; ++sweep) {
        double off = m[0][1] * m[0][1] + m[0][2] * m[0][2] + m[1][2] * m[1][2];
        if (off < 1e-30) break;
        for (int p = 0; p < 2; ++p)
            for (int q = p + 1; q < 3; ++q) {
                if (std::abs(m[p][q]) < 1e-300) continue;
                double theta = (m[q][q] - m[p][p]) / (2.0 * m[p][q]);
                double t = (theta >= 0 ? 1.0 : -1.0) / (std::abs(theta) + std::sqrt(theta * theta + 1.0));
                double c = 1.0 / std::sqrt(t * t + 1.0), s = t * c;
                for (int k = 0; k < 3; ++k) {  // m = m J (columns p, q)
                    double kp = m[p][k], kq = m[q][k];
                    m[p][k] = c * kp - s * kq;
                    m[q][k] = s * kp + c * kq;
                }
                for (int k = 0; k < 3; ++k) {  // m = J^T m (rows p, q)
                    double pk = m[k][p], qk = m[k][q];
                    m[k][p] = c * pk - s * qk;
                    m[k][q] = s * pk + c * qk;
                }
                for (int k = 0; k < 3; ++k) {  // v = v J
                    double kp = v[p][k], kq = v[q][k];
                    v[p][k] = c * kp - s * kq;
                    v[q][k] = s * kp + c * kq;
                }
            }
    }
    return v;
}

// ---- geometry rules ----

bool containsCentre(const ModelFrame& frame, const Shape& s) {
    glm::vec3 c = 0.5f * (frame.lo + frame.hi);
    return s.lo.x <= c.x && c.x <= s.hi.x && s.lo.z <= c.z && c.z <= s.hi.z;
}

// A pot, soil or base plate: low, on the ground under the model's centre, bulky or lying flat.
bool isBasePiece(const ModelFrame& frame, const Shape& s) {
    constexpr float kMaxHeight = 0.5f;  // of the model's height
    constexpr float kMinWidth = 0.15f;  // of the model's wider horizontal extent
    constexpr float kBulky = 0.3f;      // thinnest extent over the largest
    constexpr float kLevel = 0.9f;      // |y| of the thinnest axis of a horizontal sheet
    float modelWidth = std::max(frame.hi.x - frame.lo.x, frame.hi.z - frame.lo.z);
    float width = std::max(s.hi.x - s.lo.x, s.hi.z - s.lo.z);
    bool bulky = s.extents[2] >= kBulky * s.extents[0];
    bool level = std::abs(s.axes[2].y) >= kLevel;
    return isGrounded(frame, s) && !isTube(s) && s.hi.y - s.lo.y <= kMaxHeight * frame.height &&
           width >= kMinWidth * modelWidth && containsCentre(frame, s) && (bulky || level);
}

// The piece among `candidates` nearest to `piece`, or -1; boxes rule out most pairs cheaply.
int nearestOf(const std::vector<Piece>& pieces, size_t piece, const std::vector<size_t>& candidates,
              float& distance) {
    int best = -1;
    distance = INFINITY;
    for (size_t c : candidates) {
        if (c == piece || boxDistance(pieces[piece].shape, pieces[c].shape) >= distance) continue;
        float d = nearestPoints(pieces[piece].positions, pieces[c].positions, pieces[c].indices).distance;
        if (d < distance) {
            distance = d;
            best = static_cast<int>(c);
        }
    }
    return best;
}

std::string quoted(const std::string& s) { return "'" + s + "'"; }

// When nothing is named a stem: every floating piece promotes the grounded piece nearest to it.
void promoteSupports(std::vector<Piece>& pieces, const std::vector<bool>& grounded) {
    std::vector<size_t> supports;
    for (size_t i = 0; i < pieces.size(); ++i)
        if (!pieces[i].kind && grounded[i]) supports.push_back(i);
    for (size_t i = 0; i < pieces.size(); ++i) {
        if (grounded[i] || pieces[i].kind == PartKind::Static || pieces[i].kind == PartKind::Stem) continue;
        float distance = 0.0f;
        int support = nearestOf(pieces, i, supports, distance);
        if (support < 0 || pieces[static_cast<size_t>(support)].kind) continue;
        Piece& s = pieces[static_cast<size_t>(support)];
        s.kind = PartKind::Stem;
        s.reason = "geometry: grounded piece nearest to floating " + quoted(pieces[i].name) + ", holds it up";
    }
}

// Floating thin tubes touching a stem are branches; repeated so branches of branches count.
void promoteBranches(std::vector<Piece>& pieces, const ModelFrame& frame, const std::vector<bool>& grounded) {
    for (bool changed = true; changed;) {
        changed = false;
        std::vector<size_t> stems;
        for (size_t i = 0; i < pieces.size(); ++i)
            if (pieces[i].kind == PartKind::Stem) stems.push_back(i);
        for (size_t i = 0; i < pieces.size(); ++i) {
            if (pieces[i].kind || grounded[i] || !isTube(pieces[i].shape)) continue;
            float distance = 0.0f;
            int stem = nearestOf(pieces, i, stems, distance);
            if (stem < 0 || distance > frame.touch()) continue;
            pieces[i].kind = PartKind::Stem;
            pieces[i].reason =
                "geometry: thin tube touching stem " + quoted(pieces[size_t(stem)].name) + " (a branch)";
            changed = true;
        }
    }
}

std::string leafReason(const Shape& s, bool grounded) {
    constexpr float kFlat = 0.25f;  // thinnest extent over the middle one
    std::string shape = s.extents[2] <= kFlat * s.extents[1] ? "a flat sheet"
                        : isTube(s)                          ? "a thin tube"
                                                             : "a solid piece";
    return "geometry: " + shape + (grounded ? " rising from the ground" : " held above the ground");
}

}  // namespace

Shape measureShape(const std::vector<glm::vec3>& points) {
    Shape s;
    if (points.empty()) return s;
    s.lo = s.hi = points[0];
    glm::dvec3 sum(0.0);
    for (const glm::vec3& p : points) {
        s.lo = glm::min(s.lo, p);
        s.hi = glm::max(s.hi, p);
        sum += glm::dvec3(p);
    }
    glm::dvec3 mean = sum / double(points.size());
    s.centroid = glm::vec3(mean);
    glm::dmat3 covariance(0.0);
    for (const glm::vec3& p : points) {
        glm::dvec3 d = glm::dvec3(p) - mean;
        covariance += glm::outerProduct(d, d);
    }
    glm::dmat3 vectors = symmetricEigenvectors(covariance / double(points.size()));
    struct Axis {
        glm::vec3 direction;
        float extent;
    };
    Axis axes[3];
    for (int k = 0; k < 3; ++k) {
        glm::vec3 d = glm::normalize(glm::vec3(vectors[k]));
        float lo = INFINITY, hi = -INFINITY;
        for (const glm::vec3& p : points) {
            float t = glm::dot(p, d);
            lo = std::min(lo, t);
            hi = std::max(hi, t);
        }
        axes[k] = {d, hi - lo};
    }
    std::sort(std::begin(axes), std::end(axes),
              [](const Axis& a, const Axis& b) { return a.extent > b.extent; });
    for (int k = 0; k < 3; ++k) {
        s.axes[k] = axes[k].direction;
        s.extents[k] = axes[k].extent;
    }
    return s;
}

float boxDistance(const Shape& a, const Shape& b) {
    glm::vec3 gap = glm::max(glm::vec3(0.0f), glm::max(a.lo - b.hi, b.lo - a.hi));
    return glm::length(gap);
}

bool isTube(const Shape& s) {
    constexpr float kElongation = 4.0f;  // length over width
    constexpr float kRound = 0.35f;      // thickness over width: not a strip
    return s.extents[0] >= kElongation * s.extents[1] && s.extents[2] >= kRound * s.extents[1] &&
           s.extents[0] > 0.0f;
}

ModelFrame frameOf(const std::vector<Piece>& pieces) {
    ModelFrame f;
    if (pieces.empty()) return f;
    f.lo = pieces[0].shape.lo;
    f.hi = pieces[0].shape.hi;
    for (const Piece& p : pieces) {
        f.lo = glm::min(f.lo, p.shape.lo);
        f.hi = glm::max(f.hi, p.shape.hi);
    }
    f.height = f.hi.y - f.lo.y;
    f.diagonal = glm::length(f.hi - f.lo);
    return f;
}

bool isGrounded(const ModelFrame& frame, const Shape& shape) { return shape.lo.y <= frame.ground(); }

void classifyByRules(std::vector<SourcePart>& parts, const ModelOptions& options) {
    for (SourcePart& part : parts) {
        struct Named {
            const char* what;
            const std::string* name;
        };
        const Named names[] = {
            {"node", &part.nodeName}, {"mesh", &part.meshName}, {"material", &part.materialName}};
        for (const Named& n : names) {
            auto it = n.name->empty() ? options.partKinds.end() : options.partKinds.find(*n.name);
            if (it == options.partKinds.end()) continue;
            part.kind = it->second;
            part.reason = std::string("mapped by name: ") + n.what + " " + quoted(*n.name);
            break;
        }
        if (!part.kind && part.extrasKind) {
            part.kind = part.extrasKind;
            part.reason = "glTF extras: " + part.extrasWhere;
        }
        for (const Named& n : names) {
            if (part.kind) break;
            const Keyword* k = kindFromName(*n.name);
            if (!k) continue;
            part.kind = k->kind;
            part.reason = std::string("name: ") + n.what + " " + quoted(*n.name) + " says " + quoted(k->word);
        }
    }
}

void classifyByGeometry(std::vector<Piece>& pieces) {
    ModelFrame frame = frameOf(pieces);
    for (Piece& p : pieces)
        if (!p.kind && isBasePiece(frame, p.shape)) {
            p.kind = PartKind::Static;
            p.reason = "geometry: a low, wide piece on the ground under the model (a pot or base)";
        }
    std::vector<size_t> statics;
    for (size_t i = 0; i < pieces.size(); ++i)
        if (pieces[i].kind == PartKind::Static) statics.push_back(i);
    std::vector<bool> grounded(pieces.size());
    for (size_t i = 0; i < pieces.size(); ++i) {
        float distance = 0.0f;
        grounded[i] = isGrounded(frame, pieces[i].shape) ||
                      (nearestOf(pieces, i, statics, distance) >= 0 && distance <= frame.touch());
    }
    bool named =
        std::any_of(pieces.begin(), pieces.end(), [](const Piece& p) { return p.kind == PartKind::Stem; });
    if (!named) promoteSupports(pieces, grounded);
    promoteBranches(pieces, frame, grounded);
    for (size_t i = 0; i < pieces.size(); ++i)
        if (!pieces[i].kind) {
            pieces[i].kind = PartKind::Leaf;
            pieces[i].reason = leafReason(pieces[i].shape, grounded[i]);
        }
}

}  // namespace frond
