// The sertype/serdata pair that lets Cyclone carry samples as opaque bytes. What Cyclone needs
// of a serdata: its serialized size and bytes (to send), building one from received fragments,
// and trivial key handling (ROS 2 topics are keyless). The layout follows what
// rmw_cyclonedds_cpp's serdata does for the same purpose.
#include "raw_cdr_type.hpp"

#include <dds/ddsi/ddsi_serdata.h>
#include <dds/ddsi/ddsi_sertype.h>
#include <dds/ddsi/q_radmin.h>

#include <algorithm>
#include <cstring>
#include <functional>
#include <memory>
#include <new>

namespace tether::ros2 {
namespace {

struct RawSertype : ddsi_sertype {};

struct RawSerdata : ddsi_serdata {
  RawSerdata(const ddsi_sertype* type, ddsi_serdata_kind kind) : ddsi_serdata{} {
    ddsi_serdata_init(this, type, kind);
    // Keyless: every sample is of the one instance, so all share the type's hash.
    if (type) hash = type->serdata_basehash;
  }
  // Cyclone may read up to the next multiple of 4 past the size: the buffer is padded with
  // zeros so that those bytes are defined. Only the padding is zeroed (a received sample's
  // bytes are all written by the copy from the fragments: no pass over 1 MB of zeros).
  static size_t padded(size_t n) { return (n + 3) & ~size_t{3}; }
  char* allocate(size_t n) {
    size = n;
    mem.reset(new char[padded(n)]);
    std::memset(mem.get() + n, 0, padded(n) - n);
    data = mem.get();
    return mem.get();
  }
  // A sample made by a codec: kept as it is when its string has room for the padding.
  void take(std::string&& bytes) {
    size = bytes.size();
    if (bytes.capacity() >= padded(size)) {
      str = std::move(bytes);
      str.resize(padded(size));
      data = str.data();
    } else {
      std::memcpy(allocate(size), bytes.data(), size);
    }
  }
  size_t size = 0;
  const char* data = nullptr;
  std::string str;
  std::unique_ptr<char[]> mem;
};

RawSerdata* raw(ddsi_serdata* d) { return static_cast<RawSerdata*>(d); }
const RawSerdata* raw(const ddsi_serdata* d) { return static_cast<const RawSerdata*>(d); }

// --- serdata ---

bool sd_eqkey(const ddsi_serdata*, const ddsi_serdata*) { return true; }

uint32_t sd_size(const ddsi_serdata* d) { return static_cast<uint32_t>(raw(d)->size); }

void sd_free(ddsi_serdata* d) { delete raw(d); }

// A serdata with room for `size` bytes (its buffer in *buf); null when memory runs out, as
// Cyclone expects of these callbacks (no exception may cross into C).
RawSerdata* new_serdata(const ddsi_sertype* type, ddsi_serdata_kind kind, size_t size, char** buf) {
  auto* d = new (std::nothrow) RawSerdata(type, kind);
  if (!d) return nullptr;
  try {
    *buf = d->allocate(size);
  } catch (...) {
    delete d;
    return nullptr;
  }
  return d;
}

ddsi_serdata* sd_from_ser(const ddsi_sertype* type, ddsi_serdata_kind kind,
                          const nn_rdata* fragchain, size_t size) {
  char* buf = nullptr;
  RawSerdata* d = new_serdata(type, kind, size, &buf);
  if (!d) return nullptr;
  // Fragments may overlap; each adds the bytes past what is already there.
  uint32_t off = 0;
  while (fragchain) {
    if (fragchain->maxp1 > off) {
      const unsigned char* payload =
          NN_RMSG_PAYLOADOFF(fragchain->rmsg, NN_RDATA_PAYLOAD_OFF(fragchain));
      const uint32_t end = std::min<uint32_t>(fragchain->maxp1, static_cast<uint32_t>(size));
      if (end > off) std::memcpy(buf + off, payload + off - fragchain->min, end - off);
      off = fragchain->maxp1;
    }
    fragchain = fragchain->nextfrag;
  }
  return d;
}

ddsi_serdata* sd_from_ser_iov(const ddsi_sertype* type, ddsi_serdata_kind kind,
                              ddsrt_msg_iovlen_t niov, const ddsrt_iovec_t* iov, size_t size) {
  char* buf = nullptr;
  RawSerdata* d = new_serdata(type, kind, size, &buf);
  if (!d) return nullptr;
  size_t off = 0;
  for (ddsrt_msg_iovlen_t i = 0; i < niov && off < size; ++i) {
    const size_t n = std::min<size_t>(iov[i].iov_len, size - off);
    std::memcpy(buf + off, iov[i].iov_base, n);
    off += n;
  }
  return d;
}

ddsi_serdata* sd_from_keyhash(const ddsi_sertype* type, const ddsi_keyhash*) {
  return new (std::nothrow) RawSerdata(type, SDK_KEY);
}

// dds_write with this type: the sample is a std::string_view of the whole serialized sample.
ddsi_serdata* sd_from_sample(const ddsi_sertype* type, ddsi_serdata_kind kind, const void* sample) {
  if (kind != SDK_DATA || !sample) return new (std::nothrow) RawSerdata(type, kind);
  const auto* bytes = static_cast<const std::string_view*>(sample);
  char* buf = nullptr;
  RawSerdata* d = new_serdata(type, kind, bytes->size(), &buf);
  if (d) std::memcpy(buf, bytes->data(), bytes->size());
  return d;
}

ddsi_serdata* sd_to_untyped(const ddsi_serdata* d) {
  auto* u = new (std::nothrow) RawSerdata(d->type, SDK_KEY);
  if (u) u->type = nullptr;
  return u;
}

void sd_to_ser(const ddsi_serdata* d, size_t off, size_t sz, void* buf) {
  const RawSerdata* r = raw(d);
  const size_t cap = r->data ? RawSerdata::padded(r->size) : 0;
  const size_t have = off < cap ? std::min(sz, cap - off) : 0;
  if (have) std::memcpy(buf, r->data + off, have);
  if (have < sz) std::memset(static_cast<char*>(buf) + have, 0, sz - have);
}

ddsi_serdata* sd_to_ser_ref(const ddsi_serdata* d, size_t off, size_t sz, ddsrt_iovec_t* ref) {
  const RawSerdata* r = raw(d);
  ref->iov_base = const_cast<char*>(r->data) + off;
  ref->iov_len = static_cast<ddsrt_iov_len_t>(sz);
  return ddsi_serdata_ref(d);
}

void sd_to_ser_unref(ddsi_serdata* d, const ddsrt_iovec_t*) { ddsi_serdata_unref(d); }

// dds_take with this type: the sample is a std::string that receives the bytes.
bool sd_to_sample(const ddsi_serdata* d, void* sample, void**, void*) {
  if (d->kind != SDK_DATA) return true;
  const RawSerdata* r = raw(d);
  try {
    static_cast<std::string*>(sample)->assign(r->data ? r->data : "", r->size);
  } catch (...) {
    return false;
  }
  return true;
}

bool sd_untyped_to_sample(const ddsi_sertype*, const ddsi_serdata*, void*, void**, void*) {
  return true;
}

size_t sd_print(const ddsi_sertype*, const ddsi_serdata* d, char* buf, size_t bufsize) {
  return static_cast<size_t>(
      std::snprintf(buf, bufsize, "(%zu bytes of CDR)", static_cast<size_t>(raw(d)->size)));
}

void sd_get_keyhash(const ddsi_serdata*, ddsi_keyhash* buf, bool) { std::memset(buf, 0, sizeof(*buf)); }

const ddsi_serdata_ops raw_serdata_ops = {
    sd_eqkey,        sd_size,          sd_from_ser,     sd_from_ser_iov, sd_from_keyhash,
    sd_from_sample,  sd_to_ser,        sd_to_ser_ref,   sd_to_ser_unref, sd_to_sample,
    sd_to_untyped,   sd_untyped_to_sample, sd_free,     sd_print,        sd_get_keyhash,
#ifdef DDS_HAS_SHM
    nullptr,         nullptr,
#endif
};

// --- sertype ---

void st_free(ddsi_sertype* tp) {
  ddsi_sertype_fini(tp);
  delete static_cast<RawSertype*>(tp);
}
void st_zero_samples(const ddsi_sertype*, void*, size_t) {}
void st_realloc_samples(void** ptrs, const ddsi_sertype*, void*, size_t, size_t count) {
  // Only dds_take/dds_read into loans would get here; this type is read with dds_takecdr.
  for (size_t i = 0; i < count; ++i) ptrs[i] = nullptr;
}
void st_free_samples(const ddsi_sertype*, void**, size_t, dds_free_op_t) {}
// Same type name and same ops: the same type (the sample is always bytes).
bool st_equal(const ddsi_sertype*, const ddsi_sertype*) { return true; }
uint32_t st_hash(const ddsi_sertype*) { return 0x7e7e4e12u; }
size_t st_serialized_size(const ddsi_sertype*, const void* sample) {
  return static_cast<const std::string_view*>(sample)->size();
}
bool st_serialize_into(const ddsi_sertype*, const void* sample, void* dst, size_t dst_size) {
  const auto* bytes = static_cast<const std::string_view*>(sample);
  if (bytes->size() > dst_size) return false;
  std::memcpy(dst, bytes->data(), bytes->size());
  return true;
}

const ddsi_sertype_ops raw_sertype_ops = {
    ddsi_sertype_v0, nullptr, st_free, st_zero_samples, st_realloc_samples, st_free_samples,
    st_equal, st_hash,
    nullptr,  // type_id: no XTypes type information, so matching is by type name, as with rmw
    nullptr,  // type_map
    nullptr,  // type_info
    nullptr,  // derive_sertype: one data representation only
    st_serialized_size, st_serialize_into,
};

}  // namespace

ddsi_sertype* make_raw_cdr_sertype(const std::string& dds_type_name) {
  auto* st = new RawSertype{};
  ddsi_sertype_init_flags(st, dds_type_name.c_str(), &raw_sertype_ops, &raw_serdata_ops,
                          DDSI_SERTYPE_FLAG_TOPICKIND_NO_KEY);
  // XCDR1 only: what ROS 2 nodes offer and accept; an XCDR2-only peer does not match.
  st->allowed_data_representation = DDS_DATA_REPRESENTATION_FLAG_XCDR1;
  return st;
}

ddsi_serdata* make_raw_cdr_serdata(const ddsi_sertype* type, std::string_view bytes) {
  return sd_from_sample(type, SDK_DATA, &bytes);
}

ddsi_serdata* make_raw_cdr_serdata(const ddsi_sertype* type, std::string&& bytes) {
  auto* d = new (std::nothrow) RawSerdata(type, SDK_DATA);
  if (!d) return nullptr;
  try {
    d->take(std::move(bytes));
  } catch (...) {
    delete d;
    return nullptr;
  }
  return d;
}

std::string_view raw_cdr_bytes(const ddsi_serdata* d) {
  if (!d || d->kind != SDK_DATA || d->ops != &raw_serdata_ops) return {};
  const RawSerdata* r = raw(d);
  return r->data ? std::string_view(r->data, r->size) : std::string_view();
}

}  // namespace tether::ros2
