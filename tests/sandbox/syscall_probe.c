/* syscall_probe.c: calls each system call the sandbox's seccomp filter refuses, with
 * arguments that would work (or fail otherwise than EPERM) without the filter, and
 * prints "NAME ERRNO" a line (0: it worked). tests/test_seccomp.py runs it sandboxed. */
#define _GNU_SOURCE
#include <errno.h>
#include <linux/io_uring.h>
#include <linux/perf_event.h>
#include <sched.h>
#include <signal.h>
#include <stdio.h>
#include <string.h>
#include <sys/ioctl.h>
#include <sys/ptrace.h>
#include <sys/socket.h>
#include <sys/ipc.h>
#include <fcntl.h>
#include <linux/falloc.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

static void report(const char* name, long result) { printf("%s %d\n", name, result < 0 ? errno : 0); }
#define TRY(name, ...) (errno = 0, report(name, syscall(__VA_ARGS__)))

static int child(void* arg) { (void)arg; return 0; }

int main(void) {
    setvbuf(stdout, NULL, _IONBF, 0);
    struct perf_event_attr attr;
    memset(&attr, 0, sizeof attr);
    attr.type = PERF_TYPE_SOFTWARE;
    attr.size = sizeof attr;
    attr.config = PERF_COUNT_SW_TASK_CLOCK;
    attr.exclude_kernel = 1;
    TRY("perf_event_open", SYS_perf_event_open, &attr, 0, -1, -1, 0);
    TRY("keyctl", SYS_keyctl, 0 /* KEYCTL_GET_KEYRING_ID */, -3 /* the session keyring */, 1);
    TRY("add_key", SYS_add_key, "user", "kfgrade", "x", 1, -3);
    TRY("request_key", SYS_request_key, "user", "kfgrade", NULL, 0);
    TRY("bpf", SYS_bpf, 0, NULL, 0);
    TRY("userfaultfd", SYS_userfaultfd, 0);
    struct io_uring_params params;
    memset(&params, 0, sizeof params);
    TRY("io_uring_setup", SYS_io_uring_setup, 4, &params);
    TRY("io_uring_enter", SYS_io_uring_enter, -1, 0, 0, 0, NULL, 0);
    TRY("io_uring_register", SYS_io_uring_register, -1, 0, NULL, 0);
    TRY("unshare", SYS_unshare, CLONE_NEWUSER | CLONE_NEWNS);
    TRY("setns", SYS_setns, 0, 0);
    TRY("mount", SYS_mount, "none", "/tmp", "tmpfs", 0, NULL);
    TRY("umount2", SYS_umount2, "/tmp", 0);
    TRY("pivot_root", SYS_pivot_root, "/tmp", "/tmp");
    TRY("ptrace", SYS_ptrace, PTRACE_TRACEME, 0, 0, 0);
    TRY("kexec_load", SYS_kexec_load, 0, 0, NULL, 0);
    TRY("kexec_file_load", SYS_kexec_file_load, -1, -1, 0, "", 0);
    TRY("init_module", SYS_init_module, NULL, 0, "");
    TRY("finit_module", SYS_finit_module, -1, "", 0);
    TRY("reboot", SYS_reboot, 0, 0, 0, NULL);
    TRY("swapon", SYS_swapon, "/nonexistent", 0);
    static char stack[65536];
    errno = 0;
    const int pid = clone(child, stack + sizeof stack, CLONE_NEWUSER | SIGCHLD, NULL);
    report("clone_newuser", pid);
    if (pid > 0) waitpid(pid, NULL, 0);
    TRY("clone3", SYS_clone3, NULL, 0);
    char c = 'x';
    int pair[2];
    TRY("ioctl_tiocsti", SYS_ioctl, 0, TIOCSTI, &c);
    TRY("socket_vsock", SYS_socket, AF_VSOCK, SOCK_STREAM, 0);
    TRY("socket_inet", SYS_socket, AF_INET, SOCK_STREAM, 0);
    TRY("socket_inet6", SYS_socket, AF_INET6, SOCK_DGRAM, 0);
    TRY("socket_netlink", SYS_socket, AF_NETLINK, SOCK_RAW, 0);
    TRY("socket_packet", SYS_socket, AF_PACKET, SOCK_RAW, 0);
    TRY("socketpair_inet", SYS_socketpair, AF_INET, SOCK_STREAM, 0, pair);
    TRY("socket_unix", SYS_socket, AF_UNIX, SOCK_STREAM, 0);  /* still allowed */
    TRY("memfd_create", SYS_memfd_create, "kfgrade", 0);
    TRY("shmget", SYS_shmget, IPC_PRIVATE, 1 << 20, IPC_CREAT | 0600);
    TRY("msgget", SYS_msgget, IPC_PRIVATE, IPC_CREAT | 0600);
    TRY("mq_open", SYS_mq_open, "kfgrade", O_CREAT | O_RDWR, 0600, NULL);
    {
        FILE* scratch = tmpfile();
        TRY("fallocate_keep_size", SYS_fallocate, fileno(scratch), FALLOC_FL_KEEP_SIZE, 0, 4096);
        TRY("fallocate", SYS_fallocate, fileno(scratch), 0, 0, 4096);  /* still allowed: it grows the size */
        fclose(scratch);
    }
    errno = 0;
    const pid_t forked = fork();  /* still allowed: a program may fork */
    if (forked == 0) _exit(0);
    report("fork", forked);
    if (forked > 0) waitpid(forked, NULL, 0);
    return 0;
}
